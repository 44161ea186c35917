/* replay.c -- main() for a fuzz target built without libFuzzer: feed each
 * file named on the command line to LLVMFuzzerTestOneInput once (the crash
 * and hang inputs of tests/corpus/, replayed by make test and make asan). */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int main(int argc, char **argv)
{
    for (int i = 1; i < argc; i++) {
        FILE *f = fopen(argv[i], "rb");
        if (!f) {
            fprintf(stderr, "replay: cannot open %s\n", argv[i]);
            return 2;
        }
        size_t cap = 1 << 16, n = 0;
        unsigned char *d = malloc(cap);
        size_t k;
        while (d && (k = fread(d + n, 1, cap - n, f)) > 0) {
            n += k;
            if (n == cap) {
                unsigned char *e = realloc(d, cap *= 2);
                if (!e)
                    free(d);
                d = e;
            }
        }
        fclose(f);
        if (!d)
            return 2;
        LLVMFuzzerTestOneInput(d, n);
        free(d);
    }
    return 0;
}
