/* msh_read.c -- gmsh ASCII mesh files, formats 2.2 and 4.1 (see mesh.h).
 *
 * Only 3-node triangles (element type 2) are kept; points, lines and every
 * other element type are skipped.  Node tags may be sparse and unordered:
 * the vertices of the mesh are the nodes used by some triangle, numbered
 * 0..nv-1 in ascending tag order (gmsh also writes geometry points that no
 * triangle uses, e.g. the centre of a sphere).  The physical tag of a
 * triangle is its first physical tag in 2.2, and in 4.1 the first physical
 * tag of its surface entity (from $Entities); 0 where there is none.
 *
 * Every error is one line "file:line: what is wrong" (or "file: ..." where
 * no single line is at fault); topology errors point at the line of the
 * offending triangle (the vertex and triangle numbers they quote count from
 * 0 over the kept vertices and triangles, not gmsh tags).
 */
#include "mesh.h"

#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>

/* Counts beyond this are treated as corrupt rather than allocated. */
#define MSH_MAX_COUNT 50000000L

/* ---- a line-aware tokenizer ---- */

typedef struct lexer {
    FILE *f;
    const char *path;
    char *buf; /* current line, tokens are cut out of it in place */
    size_t cap;
    char *p;   /* next unread character of buf; NULL: line used up */
    long line; /* number of the current line, from 1 */
    int at_eof;
    int read_error; /* errno of a failed read, 0 if none */
} lexer;

enum lex_mode { LEX_INLINE, LEX_NEWLINE };

static int lex_next_line(lexer *lx)
{
    errno = 0;
    ssize_t n = getline(&lx->buf, &lx->cap, lx->f);
    if (n < 0) {
        lx->at_eof = 1;
        lx->read_error = ferror(lx->f) ? (errno ? errno : EIO) : 0;
        lx->p = NULL;
        return 0;
    }
    lx->line++;
    lx->p = lx->buf;
    return 1;
}

/* Next token of the current line, NULL when the line has no more. */
static char *lex_token_inline(lexer *lx)
{
    char *p = lx->p;
    if (!p)
        return NULL;
    while (*p && isspace((unsigned char)*p))
        p++;
    if (!*p) {
        lx->p = NULL;
        return NULL;
    }
    char *tok = p;
    while (*p && !isspace((unsigned char)*p))
        p++;
    if (*p)
        *p++ = '\0';
    lx->p = p;
    return tok;
}

/* First token of the next non-blank line, NULL at the end of the file.
 * Records start on a new line, so whatever is left on the current line
 * (e.g. parametric coordinates we do not use) is skipped. */
static char *lex_token_newline(lexer *lx)
{
    char *tok;
    do {
        if (!lex_next_line(lx))
            return NULL;
    } while (!(tok = lex_token_inline(lx)));
    return tok;
}

static int lex_fail(const lexer *lx, ds_err *err, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

static int lex_fail(const lexer *lx, ds_err *err, const char *fmt, ...)
{
    char what[DS_ERRLEN];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(what, sizeof what, fmt, ap);
    va_end(ap);
    return ds_fail(err, DS_EINPUT, "%s:%ld: %s", lx->path, lx->line, what);
}

/* A token made printable and short for an error message. */
static const char *shown(const char *tok, char out[40])
{
    size_t i = 0;
    for (; tok[i] && i < 32; i++)
        out[i] = isprint((unsigned char)tok[i]) ? tok[i] : '?';
    strcpy(out + i, tok[i] ? "..." : "");
    return out;
}

static int lex_get(lexer *lx, int mode, const char *what, char **tok, ds_err *err)
{
    *tok = mode == LEX_INLINE ? lex_token_inline(lx) : lex_token_newline(lx);
    if (*tok)
        return DS_OK;
    if (lx->read_error)
        return ds_fail(err, DS_EINPUT, "%s:%ld: read error: %s", lx->path, lx->line, strerror(lx->read_error));
    if (mode == LEX_INLINE)
        return lex_fail(lx, err, "line ends before %s", what);
    return lex_fail(lx, err, "file ends before %s (truncated file?)", what);
}

static int lex_long(lexer *lx, int mode, long lo, long hi, const char *what, long *out, ds_err *err)
{
    char *tok, *end, sh[40];
    DS_TRY(lex_get(lx, mode, what, &tok, err));
    errno = 0;
    long v = strtol(tok, &end, 10);
    if (*end || end == tok || errno)
        return lex_fail(lx, err, "expected %s (an integer), found '%s'", what, shown(tok, sh));
    if (v < lo || v > hi)
        return lex_fail(lx, err, "%s %ld out of range %ld..%ld", what, v, lo, hi);
    *out = v;
    return DS_OK;
}

static int lex_double(lexer *lx, int mode, const char *what, double *out, ds_err *err)
{
    char *tok, *end, sh[40];
    DS_TRY(lex_get(lx, mode, what, &tok, err));
    double v = strtod(tok, &end);
    if (*end || end == tok)
        return lex_fail(lx, err, "expected %s (a number), found '%s'", what, shown(tok, sh));
    if (!isfinite(v))
        return lex_fail(lx, err, "%s is not finite ('%s')", what, shown(tok, sh));
    *out = v;
    return DS_OK;
}

static int lex_expect(lexer *lx, const char *keyword, ds_err *err)
{
    char *tok, sh[40];
    DS_TRY(lex_get(lx, LEX_NEWLINE, keyword, &tok, err));
    if (strcmp(tok, keyword) != 0)
        return lex_fail(lx, err, "expected %s, found '%s' (wrong count in the section header?)", keyword,
                        shown(tok, sh));
    return DS_OK;
}

/* Skip tokens given as strings (bounding boxes, bounding entities). */
static int lex_skip(lexer *lx, long n, const char *what, ds_err *err)
{
    char *tok;
    for (long i = 0; i < n; i++)
        DS_TRY(lex_get(lx, LEX_INLINE, what, &tok, err));
    return DS_OK;
}

/* ---- what the file holds, before renumbering ---- */

typedef struct raw_msh {
    int version; /* 2 or 4 */
    long nnode, node_cap;
    long *node_tag;
    long *node_line;
    double *node_x;
    long ntri, tri_cap;
    long *tri_node; /* 3 node tags per triangle */
    int *tri_phys;  /* 2.2: physical tag; 4.1: surface entity tag, resolved at the end */
    long *tri_line;
    long nsurf, surf_cap; /* 4.1 $Entities: surface entity -> physical tag */
    long *surf_tag;
    int *surf_phys;
    long nodes_line, elements_line; /* where the sections start, 0 if absent */
    long other_elements;
} raw_msh;

static void raw_free(raw_msh *r)
{
    free(r->node_tag);
    free(r->node_line);
    free(r->node_x);
    free(r->tri_node);
    free(r->tri_phys);
    free(r->tri_line);
    free(r->surf_tag);
    free(r->surf_phys);
}

/* Grow *p to hold at least n items of size sz (doubling). */
static int grow(void **p, long *cap, long n, size_t sz)
{
    if (n <= *cap)
        return 1;
    long c = *cap > 0 ? *cap : 64;
    while (c < n)
        c *= 2;
    void *q = realloc(*p, (size_t)c * sz);
    if (!q)
        return 0;
    *p = q;
    *cap = c;
    return 1;
}

static int push_node(raw_msh *r, long tag, long line, const double *x, ds_err *err)
{
    long c1 = r->node_cap, c2 = r->node_cap, c3 = r->node_cap;
    if (!grow((void **)&r->node_tag, &c1, r->nnode + 1, sizeof(long)) ||
        !grow((void **)&r->node_line, &c2, r->nnode + 1, sizeof(long)) ||
        !grow((void **)&r->node_x, &c3, r->nnode + 1, 3 * sizeof(double)))
        return ds_fail(err, DS_ENUMERIC, "out of memory reading nodes");
    r->node_cap = c1;
    r->node_tag[r->nnode] = tag;
    r->node_line[r->nnode] = line;
    memcpy(r->node_x + 3 * r->nnode, x, 3 * sizeof(double));
    r->nnode++;
    return DS_OK;
}

static int push_triangle(raw_msh *r, const long *node, int phys, long line, ds_err *err)
{
    long c1 = r->tri_cap, c2 = r->tri_cap, c3 = r->tri_cap;
    if (!grow((void **)&r->tri_node, &c1, r->ntri + 1, 3 * sizeof(long)) ||
        !grow((void **)&r->tri_phys, &c2, r->ntri + 1, sizeof(int)) ||
        !grow((void **)&r->tri_line, &c3, r->ntri + 1, sizeof(long)))
        return ds_fail(err, DS_ENUMERIC, "out of memory reading elements");
    r->tri_cap = c1;
    memcpy(r->tri_node + 3 * r->ntri, node, 3 * sizeof(long));
    r->tri_phys[r->ntri] = phys;
    r->tri_line[r->ntri] = line;
    r->ntri++;
    return DS_OK;
}

/* ---- sections ---- */

static int read_mesh_format(lexer *lx, raw_msh *r, ds_err *err)
{
    char *tok, sh[40];
    tok = lex_token_newline(lx);
    if (!tok && lx->read_error)
        return ds_fail(err, DS_EINPUT, "%s: read error: %s", lx->path, strerror(lx->read_error));
    if (!tok)
        return ds_fail(err, DS_EINPUT, "%s: empty file, not a gmsh mesh", lx->path);
    if (strcmp(tok, "$MeshFormat") != 0)
        return lex_fail(lx, err, "not a gmsh mesh file: expected $MeshFormat, found '%s'", shown(tok, sh));
    DS_TRY(lex_get(lx, LEX_NEWLINE, "the format version", &tok, err));
    if (!strcmp(tok, "2.2") || !strcmp(tok, "2.1") || !strcmp(tok, "2.0") || !strcmp(tok, "2"))
        r->version = 2;
    else if (!strcmp(tok, "4.1"))
        r->version = 4;
    else
        return lex_fail(lx, err, "unsupported msh format version '%s' (this reader reads ASCII 2.2 and 4.1)",
                        shown(tok, sh));
    long file_type, data_size;
    DS_TRY(lex_long(lx, LEX_INLINE, 0, LONG_MAX, "the file type", &file_type, err));
    if (file_type == 1)
        return lex_fail(lx, err, "binary msh file; save it as ASCII (gmsh -format msh22, without -bin)");
    if (file_type != 0)
        return lex_fail(lx, err, "unknown file type %ld (0 = ASCII)", file_type);
    DS_TRY(lex_long(lx, LEX_INLINE, 0, LONG_MAX, "the data size", &data_size, err));
    return lex_expect(lx, "$EndMeshFormat", err);
}

static int read_node_coords(lexer *lx, raw_msh *r, long tag, ds_err *err)
{
    double x[3];
    DS_TRY(lex_double(lx, r->version == 2 ? LEX_INLINE : LEX_NEWLINE, "node x coordinate", &x[0], err));
    DS_TRY(lex_double(lx, LEX_INLINE, "node y coordinate", &x[1], err));
    DS_TRY(lex_double(lx, LEX_INLINE, "node z coordinate", &x[2], err));
    return push_node(r, tag, lx->line, x, err);
}

static int read_nodes_v2(lexer *lx, raw_msh *r, ds_err *err)
{
    long n, tag;
    DS_TRY(lex_long(lx, LEX_NEWLINE, 0, MSH_MAX_COUNT, "the number of nodes", &n, err));
    for (long i = 0; i < n; i++) {
        DS_TRY(lex_long(lx, LEX_NEWLINE, 1, LONG_MAX, "a node tag", &tag, err));
        DS_TRY(read_node_coords(lx, r, tag, err));
    }
    return lex_expect(lx, "$EndNodes", err);
}

/* 4.1: blocks of (entity, parametric flag, count), then the count tags,
 * then the count coordinate lines. */
static int read_nodes_v4(lexer *lx, raw_msh *r, ds_err *err)
{
    long nblocks, n, tmin, tmax;
    DS_TRY(lex_long(lx, LEX_NEWLINE, 0, MSH_MAX_COUNT, "the number of node blocks", &nblocks, err));
    DS_TRY(lex_long(lx, LEX_INLINE, 0, MSH_MAX_COUNT, "the number of nodes", &n, err));
    DS_TRY(lex_long(lx, LEX_INLINE, 0, LONG_MAX, "the smallest node tag", &tmin, err));
    DS_TRY(lex_long(lx, LEX_INLINE, 0, LONG_MAX, "the largest node tag", &tmax, err));
    for (long b = 0; b < nblocks; b++) {
        long dim, entity, parametric, nb;
        DS_TRY(lex_long(lx, LEX_NEWLINE, 0, 3, "the entity dimension of a node block", &dim, err));
        DS_TRY(lex_long(lx, LEX_INLINE, LONG_MIN, LONG_MAX, "the entity tag", &entity, err));
        DS_TRY(lex_long(lx, LEX_INLINE, 0, 1, "the parametric flag", &parametric, err));
        DS_TRY(lex_long(lx, LEX_INLINE, 0, n - r->nnode, "the number of nodes in the block", &nb, err));
        long *tags = malloc((size_t)(nb > 0 ? nb : 1) * sizeof(long));
        if (!tags)
            return ds_fail(err, DS_ENUMERIC, "out of memory reading nodes");
        int rc = DS_OK;
        for (long i = 0; i < nb && rc == DS_OK; i++)
            rc = lex_long(lx, LEX_NEWLINE, 1, LONG_MAX, "a node tag", &tags[i], err);
        for (long i = 0; i < nb && rc == DS_OK; i++)
            rc = read_node_coords(lx, r, tags[i], err);
        free(tags);
        DS_TRY(rc);
    }
    if (r->nnode != n)
        return lex_fail(lx, err, "the node blocks hold %ld nodes, the header says %ld", r->nnode, n);
    return lex_expect(lx, "$EndNodes", err);
}

static int read_elements_v2(lexer *lx, raw_msh *r, ds_err *err)
{
    long n;
    DS_TRY(lex_long(lx, LEX_NEWLINE, 0, MSH_MAX_COUNT, "the number of elements", &n, err));
    for (long i = 0; i < n; i++) {
        long tag, type, ntags, t, node[3];
        DS_TRY(lex_long(lx, LEX_NEWLINE, 1, LONG_MAX, "an element tag", &tag, err));
        DS_TRY(lex_long(lx, LEX_INLINE, 1, LONG_MAX, "the element type", &type, err));
        DS_TRY(lex_long(lx, LEX_INLINE, 0, 1000, "the number of element tags", &ntags, err));
        int phys = 0;
        for (long j = 0; j < ntags; j++) {
            DS_TRY(lex_long(lx, LEX_INLINE, LONG_MIN, LONG_MAX, "an element tag", &t, err));
            if (j == 0)
                phys = t > INT_MAX || t < INT_MIN ? -1 : (int)t;
        }
        if (type != 2) {
            r->other_elements++;
            continue;
        }
        for (int k = 0; k < 3; k++)
            DS_TRY(lex_long(lx, LEX_INLINE, LONG_MIN, LONG_MAX, "the 3 node tags of a triangle", &node[k], err));
        DS_TRY(push_triangle(r, node, phys, lx->line, err));
    }
    return lex_expect(lx, "$EndElements", err);
}

static int read_elements_v4(lexer *lx, raw_msh *r, ds_err *err)
{
    long nblocks, n, tmin, tmax, count = 0;
    DS_TRY(lex_long(lx, LEX_NEWLINE, 0, MSH_MAX_COUNT, "the number of element blocks", &nblocks, err));
    DS_TRY(lex_long(lx, LEX_INLINE, 0, MSH_MAX_COUNT, "the number of elements", &n, err));
    DS_TRY(lex_long(lx, LEX_INLINE, 0, LONG_MAX, "the smallest element tag", &tmin, err));
    DS_TRY(lex_long(lx, LEX_INLINE, 0, LONG_MAX, "the largest element tag", &tmax, err));
    for (long b = 0; b < nblocks; b++) {
        long dim, entity, type, nb, tag, node[3];
        DS_TRY(lex_long(lx, LEX_NEWLINE, 0, 3, "the entity dimension of an element block", &dim, err));
        DS_TRY(lex_long(lx, LEX_INLINE, INT_MIN, INT_MAX, "the entity tag", &entity, err));
        DS_TRY(lex_long(lx, LEX_INLINE, 1, LONG_MAX, "the element type", &type, err));
        DS_TRY(lex_long(lx, LEX_INLINE, 0, n - count, "the number of elements in the block", &nb, err));
        count += nb;
        for (long i = 0; i < nb; i++) {
            DS_TRY(lex_long(lx, LEX_NEWLINE, 1, LONG_MAX, "an element tag", &tag, err));
            if (type != 2 || dim != 2) {
                r->other_elements++;
                continue;
            }
            for (int k = 0; k < 3; k++)
                DS_TRY(lex_long(lx, LEX_INLINE, LONG_MIN, LONG_MAX, "the 3 node tags of a triangle", &node[k],
                                err));
            DS_TRY(push_triangle(r, node, (int)entity, lx->line, err));
        }
    }
    if (count != n)
        return lex_fail(lx, err, "the element blocks hold %ld elements, the header says %ld", count, n);
    return lex_expect(lx, "$EndElements", err);
}

/* One entity line of $Entities: tag, bounding box (points: position),
 * physical tags, bounding entities (not for points). */
static int read_entity(lexer *lx, raw_msh *r, int dim, ds_err *err)
{
    long tag, nphys, phys = 0, p, nbound;
    DS_TRY(lex_long(lx, LEX_NEWLINE, INT_MIN, INT_MAX, "an entity tag", &tag, err));
    DS_TRY(lex_skip(lx, dim == 0 ? 3 : 6, "the entity's bounding box", err));
    DS_TRY(lex_long(lx, LEX_INLINE, 0, 100000, "the number of physical tags", &nphys, err));
    for (long j = 0; j < nphys; j++) {
        DS_TRY(lex_long(lx, LEX_INLINE, INT_MIN, INT_MAX, "a physical tag", &p, err));
        if (j == 0)
            phys = p;
    }
    if (dim > 0) {
        DS_TRY(lex_long(lx, LEX_INLINE, 0, MSH_MAX_COUNT, "the number of bounding entities", &nbound, err));
        DS_TRY(lex_skip(lx, nbound, "a bounding entity", err));
    }
    if (dim != 2)
        return DS_OK;
    long c1 = r->surf_cap, c2 = r->surf_cap;
    if (!grow((void **)&r->surf_tag, &c1, r->nsurf + 1, sizeof(long)) ||
        !grow((void **)&r->surf_phys, &c2, r->nsurf + 1, sizeof(int)))
        return ds_fail(err, DS_ENUMERIC, "out of memory reading entities");
    r->surf_cap = c1;
    r->surf_tag[r->nsurf] = tag;
    r->surf_phys[r->nsurf] = (int)phys;
    r->nsurf++;
    return DS_OK;
}

static int read_entities_v4(lexer *lx, raw_msh *r, ds_err *err)
{
    long count[4];
    DS_TRY(lex_long(lx, LEX_NEWLINE, 0, MSH_MAX_COUNT, "the number of points", &count[0], err));
    DS_TRY(lex_long(lx, LEX_INLINE, 0, MSH_MAX_COUNT, "the number of curves", &count[1], err));
    DS_TRY(lex_long(lx, LEX_INLINE, 0, MSH_MAX_COUNT, "the number of surfaces", &count[2], err));
    DS_TRY(lex_long(lx, LEX_INLINE, 0, MSH_MAX_COUNT, "the number of volumes", &count[3], err));
    for (int dim = 0; dim < 4; dim++)
        for (long i = 0; i < count[dim]; i++)
            DS_TRY(read_entity(lx, r, dim, err));
    return lex_expect(lx, "$EndEntities", err);
}

/* Sections this reader has no use for ($PhysicalNames, $NodeData, ...). */
static int skip_section(lexer *lx, const char *name, ds_err *err)
{
    char end[64], *tok;
    snprintf(end, sizeof end, "$End%s", name + 1);
    do
        DS_TRY(lex_get(lx, LEX_NEWLINE, end, &tok, err));
    while (strcmp(tok, end) != 0);
    return DS_OK;
}

static int read_sections(lexer *lx, raw_msh *r, ds_err *err)
{
    char *tok, sh[40];
    DS_TRY(read_mesh_format(lx, r, err));
    while ((tok = lex_token_newline(lx))) {
        if (tok[0] != '$')
            return lex_fail(lx, err, "expected a section ($Nodes, $Elements, ...), found '%s'", shown(tok, sh));
        int twice = (!strcmp(tok, "$Nodes") && r->nodes_line) || (!strcmp(tok, "$Elements") && r->elements_line);
        if (twice)
            return lex_fail(lx, err, "second %s section", tok);
        if (!strcmp(tok, "$Nodes")) {
            r->nodes_line = lx->line;
            DS_TRY(r->version == 2 ? read_nodes_v2(lx, r, err) : read_nodes_v4(lx, r, err));
        } else if (!strcmp(tok, "$Elements")) {
            r->elements_line = lx->line;
            DS_TRY(r->version == 2 ? read_elements_v2(lx, r, err) : read_elements_v4(lx, r, err));
        } else if (!strcmp(tok, "$Entities") && r->version == 4) {
            DS_TRY(read_entities_v4(lx, r, err));
        } else {
            if (strlen(tok) > 40)
                return lex_fail(lx, err, "unknown section '%s'", shown(tok, sh));
            DS_TRY(skip_section(lx, tok, err));
        }
    }
    if (lx->read_error)
        return ds_fail(err, DS_EINPUT, "%s:%ld: read error: %s", lx->path, lx->line, strerror(lx->read_error));
    if (!r->nodes_line)
        return ds_fail(err, DS_EINPUT, "%s:%ld: no $Nodes section", lx->path, lx->line);
    if (!r->elements_line)
        return ds_fail(err, DS_EINPUT, "%s:%ld: no $Elements section", lx->path, lx->line);
    if (r->ntri == 0)
        return ds_fail(err, DS_EINPUT, "%s:%ld: no triangle elements (type 2) in $Elements, only %ld other elements",
                       lx->path, r->elements_line, r->other_elements);
    return DS_OK;
}

/* ---- from file numbering to the mesh ---- */

typedef struct tag_index {
    long tag, index;
} tag_index;

static int tag_index_cmp(const void *pa, const void *pb)
{
    const tag_index *a = pa, *b = pb;
    return (a->tag > b->tag) - (a->tag < b->tag);
}

static int surface_physical(const raw_msh *r, long entity)
{
    for (long i = 0; i < r->nsurf; i++)
        if (r->surf_tag[i] == entity)
            return r->surf_phys[i];
    return 0;
}

/* Map node tags to vertices 0..nv-1 (used nodes only, ascending tag) and
 * fill the mesh arrays. */
static int assemble(const raw_msh *r, const char *path, mesh *m, ds_err *err)
{
    int rc = DS_OK;
    tag_index *byt = malloc((size_t)(r->nnode > 0 ? r->nnode : 1) * sizeof *byt);
    char *used = ds_calloc((size_t)r->nnode, 1);
    m->tri = malloc((size_t)3 * r->ntri * sizeof(int));
    m->tri_tag = malloc((size_t)r->ntri * sizeof(int));
    if (!byt || !used || !m->tri || !m->tri_tag) {
        rc = ds_fail(err, DS_ENUMERIC, "%s: out of memory", path);
        goto done;
    }
    for (long i = 0; i < r->nnode; i++)
        byt[i] = (tag_index){r->node_tag[i], i};
    qsort(byt, (size_t)r->nnode, sizeof *byt, tag_index_cmp);
    for (long i = 1; i < r->nnode; i++)
        if (byt[i].tag == byt[i - 1].tag) {
            rc = ds_fail(err, DS_EINPUT, "%s:%ld: node tag %ld defined twice (first on line %ld)", path,
                         r->node_line[byt[i].index], byt[i].tag, r->node_line[byt[i - 1].index]);
            goto done;
        }
    for (long t = 0; t < r->ntri; t++)
        for (int k = 0; k < 3; k++) {
            tag_index key = {r->tri_node[3 * t + k], 0};
            tag_index *hit = bsearch(&key, byt, (size_t)r->nnode, sizeof *byt, tag_index_cmp);
            if (!hit) {
                rc = ds_fail(err, DS_EINPUT, "%s:%ld: triangle refers to node %ld, which $Nodes does not define%s",
                             path, r->tri_line[t], key.tag,
                             r->nnode ? "" : " (no nodes at all)");
                goto done;
            }
            used[hit - byt] = 1;
            m->tri[3 * t + k] = (int)(hit - byt); /* position in tag order, renumbered below */
        }
    /* number the used nodes in ascending tag order */
    long *rank = malloc((size_t)(r->nnode > 0 ? r->nnode : 1) * sizeof *rank);
    if (!rank) {
        rc = ds_fail(err, DS_ENUMERIC, "%s: out of memory", path);
        goto done;
    }
    int nv = 0;
    for (long s = 0; s < r->nnode; s++)
        rank[s] = used[s] ? nv++ : -1;
    m->nv = nv;
    m->nt = (int)r->ntri;
    m->x0 = malloc((size_t)3 * (nv > 0 ? nv : 1) * sizeof(double));
    if (!m->x0) {
        free(rank);
        rc = ds_fail(err, DS_ENUMERIC, "%s: out of memory", path);
        goto done;
    }
    for (long s = 0; s < r->nnode; s++)
        if (rank[s] >= 0)
            memcpy(m->x0 + 3 * rank[s], r->node_x + 3 * byt[s].index, 3 * sizeof(double));
    for (long i = 0; i < 3 * r->ntri; i++)
        m->tri[i] = (int)rank[m->tri[i]];
    for (long t = 0; t < r->ntri; t++)
        m->tri_tag[t] = r->version == 4 ? surface_physical(r, r->tri_phys[t]) : r->tri_phys[t];
    free(rank);
done:
    free(byt);
    free(used);
    return rc;
}

int mesh_read_msh(const char *path, int kind, mesh *m, ds_err *err)
{
    memset(m, 0, sizeof *m);
    FILE *f = fopen(path, "r");
    if (!f)
        return ds_fail(err, DS_EINPUT, "%s: cannot open mesh file: %s", path, strerror(errno));
    lexer lx = {.f = f, .path = path};
    raw_msh r = {0};
    int rc = read_sections(&lx, &r, err);
    free(lx.buf);
    fclose(f);
    if (rc == DS_OK && r.ntri > INT_MAX / 3)
        rc = ds_fail(err, DS_EINPUT, "%s: %ld triangles is too many", path, r.ntri);
    if (rc == DS_OK)
        rc = assemble(&r, path, m, err);
    if (rc == DS_OK) {
        snprintf(m->path, sizeof m->path, "%s", path);
        m->kind = kind;
        int bad = -1;
        rc = mesh_build_topology_at(m, &bad, err);
        if (rc != DS_OK && err) {
            char what[DS_ERRLEN];
            snprintf(what, sizeof what, "%s", err->msg);
            if (bad >= 0 && bad < r.ntri)
                ds_fail(err, rc, "%s:%ld: %s", path, r.tri_line[bad], what);
            else
                ds_fail(err, rc, "%s: %s", path, what);
        }
    }
    raw_free(&r);
    if (rc != DS_OK)
        mesh_free(m);
    return rc;
}
