/* test_msh_errors.c -- malformed mesh files are rejected with DS_EINPUT and
 * one line naming the file, the line at fault (where there is one) and the
 * defect.  Fixtures: the .msh files in tests/data/bad, small hand-made files, each a
 * tetrahedron (or its pieces) with one thing wrong.  Run from the
 * repository root. */
#include "mesh.h"
#include "testutil.h"

#include <math.h>
#include <string.h>

typedef struct bad_case {
    const char *name;  /* check name */
    const char *path;
    int kind;
    long line;         /* the line the message must name, 0: none applies */
    const char *says;  /* a phrase the message must contain */
} bad_case;

static const bad_case cases[] = {
    {"missing_file_rejected", "tests/data/bad/no_such_file.msh", MESH_DROPLET, 0, "cannot open"},
    {"truncated_file_rejected", "tests/data/bad/truncated.msh", MESH_DROPLET, 14, "truncated"},
    {"unknown_format_version_rejected", "tests/data/bad/unknown_format.msh", MESH_DROPLET, 2, "version"},
    {"not_a_msh_file_rejected", "tests/data/bad/not_msh.msh", MESH_DROPLET, 1, "not a gmsh mesh"},
    {"binary_file_rejected", "tests/data/bad/binary.msh", MESH_DROPLET, 2, "binary"},
    {"line_elements_only_rejected", "tests/data/bad/lines_only.msh", MESH_DROPLET, 11, "no triangle"},
    {"node_index_out_of_range_rejected", "tests/data/bad/index_out_of_range.msh", MESH_DROPLET, 16, "node 9"},
    {"unknown_node_tag_v41_rejected", "tests/data/bad/unknown_node_tag_v41.msh", MESH_DROPLET, 27, "node 50"},
    {"nan_coordinate_rejected", "tests/data/bad/nan_coordinate.msh", MESH_DROPLET, 8, "not finite"},
    {"degenerate_triangle_rejected", "tests/data/bad/degenerate_triangle.msh", MESH_DROPLET, 17, "degenerate"},
    {"nonmanifold_edge_rejected", "tests/data/bad/nonmanifold_edge.msh", MESH_DROPLET, 18, "non-manifold"},
    {"open_droplet_rejected", "tests/data/bad/open_droplet.msh", MESH_DROPLET, 13, "open"},
    {"inconsistent_orientation_rejected", "tests/data/bad/inconsistent_orientation.msh", MESH_DROPLET, 16,
     "orientation"},
    {"closed_surface_as_sheet_rejected", "tests/data/tetra_sparse_v41.msh", MESH_SHEET, 0, "closed"},
};

/* "path:line: ..." when line > 0, "path: ..." otherwise. */
static int names_place(const char *msg, const char *path, long line)
{
    char want[300];
    if (line > 0)
        snprintf(want, sizeof want, "%s:%ld: ", path, line);
    else
        snprintf(want, sizeof want, "%s: ", path);
    return strncmp(msg, want, strlen(want)) == 0;
}

int main(void)
{
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const bad_case *c = &cases[i];
        mesh m;
        ds_err err = {0};
        int rc = mesh_read_msh(c->path, c->kind, &m, &err);
        int one_line = strchr(err.msg, '\n') == NULL;
        check(rc == DS_EINPUT && err.code == DS_EINPUT && names_place(err.msg, c->path, c->line) &&
                  strstr(err.msg, c->says) != NULL && one_line,
              c->name, "rc %d, message \"%s\" (must name %s%s%.0ld and say '%s')", rc, err.msg, c->path,
              c->line > 0 ? " line " : "", c->line, c->says);
        if (rc == DS_OK)
            mesh_free(&m);
    }

    /* the good twin of the 4.1 fixture: sparse node tags in two blocks */
    mesh m;
    ds_err err = {0};
    int rc = mesh_read_msh("tests/data/tetra_sparse_v41.msh", MESH_DROPLET, &m, &err);
    check(rc == DS_OK && m.nv == 4 && m.nt == 4 && fabs(mesh_volume(&m, m.x0) - 1.0 / 6.0) < 1e-15,
          "sparse_node_tags_v41_read", "rc %d, %d vertices, %d triangles, volume %.6f (1/6) %s", rc,
          rc == DS_OK ? m.nv : 0, rc == DS_OK ? m.nt : 0, rc == DS_OK ? mesh_volume(&m, m.x0) : 0.0,
          rc == DS_OK ? "" : err.msg);
    if (rc == DS_OK)
        mesh_free(&m);
    return test_summary();
}
