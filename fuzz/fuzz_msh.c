/* fuzz_msh.c -- libFuzzer target: the gmsh reader (src/msh_read.c) on
 * arbitrary bytes, as a droplet mesh and as a sheet mesh.  Any input must
 * give DS_OK or DS_EINPUT with a message, never a crash, a sanitizer report
 * or a hang.  make fuzz runs it; fuzz/replay.c replays tests/corpus/msh. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "mesh.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static char path[64];
    if (!path[0])
        snprintf(path, sizeof path, "/tmp/dropsheet-fuzz-msh.%ld.msh", (long)getpid());
    FILE *f = fopen(path, "wb");
    if (!f)
        abort();
    if (size && fwrite(data, 1, size, f) != size)
        abort();
    fclose(f);
    for (int kind = MESH_DROPLET; kind <= MESH_SHEET; kind++) {
        mesh m;
        ds_err err = {0};
        memset(&m, 0, sizeof m);
        int rc = mesh_read_msh(path, kind, &m, &err);
        if (rc == DS_OK)
            mesh_free(&m);
        else if (rc != DS_EINPUT || !err.msg[0] || strchr(err.msg, '\n'))
            abort(); /* a reader error is bad input with one line */
    }
    return 0;
}
