/* fuzz_params.c -- libFuzzer target: the option parser (src/params.c) on
 * arbitrary command lines: the input split at NUL bytes and newlines into
 * at most 40 arguments after "dropsheet".  Any command line must give DS_OK
 * or DS_EINPUT with one line, never a crash, a sanitizer report or a hang. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "params.h"

#define MAX_ARGS 40

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *buf = malloc(size + 1);
    if (!buf)
        return 0;
    memcpy(buf, data, size);
    buf[size] = '\0';
    char *argv[MAX_ARGS + 2];
    int argc = 0;
    argv[argc++] = "dropsheet";
    char *s = buf;
    for (size_t i = 0; i <= size && argc <= MAX_ARGS; i++)
        if (buf[i] == '\0' || buf[i] == '\n') {
            buf[i] = '\0';
            argv[argc++] = s;
            s = buf + i + 1;
        }
    argv[argc] = NULL;
    ds_params p;
    ds_err err = {0};
    params_defaults(&p);
    int rc = params_parse(&p, argc, argv, &err);
    if (rc != DS_OK && (rc != DS_EINPUT || !err.msg[0]))
        abort();
    free(buf);
    return 0;
}
