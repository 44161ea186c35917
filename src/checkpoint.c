/* checkpoint.c -- checkpoint and resume of a run (include/checkpoint.h). */
#include "checkpoint.h"
#include "params_json.h"

#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "provenance.h"
#include "sheet_step.h"

#define CK_FORMAT "dropsheet-checkpoint 1"

/* The command line parsed by this process (argv[1..]), for its checkpoints. */
static int g_argc;
static char **g_argv;
static int g_owned; /* arguments 1..g_owned of a resumed command line are allocated */

/* ---- bytes ---- */

static uint64_t fnv1a(uint64_t h, const void *data, size_t n)
{
    const unsigned char *c = data;
    for (size_t i = 0; i < n; i++) {
        h ^= c[i];
        h *= 1099511628211ull;
    }
    return h;
}
#define FNV0 1469598103934665603ull

static uint64_t file_hash(const char *path)
{
    FILE *f = path[0] ? fopen(path, "rb") : NULL;
    if (!f)
        return 0;
    uint64_t h = FNV0;
    char buf[65536];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, f)) > 0)
        h = fnv1a(h, buf, n);
    fclose(f);
    return h;
}

/* One stream of the payload, written (r == NULL: into the growing buffer d)
 * or read (from r): the same functions describe both directions. */
typedef struct ckio {
    char *d;
    size_t n, cap, pos;
    int reading, bad; /* bad: out of memory (writing), too short (reading) */
} ckio;

static void io(ckio *c, void *p, size_t n)
{
    if (c->bad || n == 0)
        return;
    if (c->reading) {
        if (n > c->n - c->pos) {
            c->bad = 1;
            memset(p, 0, n);
            return;
        }
        memcpy(p, c->d + c->pos, n);
        c->pos += n;
        return;
    }
    if (c->n + n > c->cap) {
        size_t cap = c->cap ? 2 * c->cap : 1 << 20;
        while (cap < c->n + n)
            cap *= 2;
        char *d = realloc(c->d, cap);
        if (!d) {
            c->bad = 1;
            return;
        }
        c->d = d;
        c->cap = cap;
    }
    memcpy(c->d + c->n, p, n);
    c->n += n;
}
#define IO(c, v) io((c), &(v), sizeof(v))

/* An int that must agree with this run's (a size); 0 if it does. */
static int io_size(ckio *c, int have)
{
    int v = have;
    IO(c, v);
    return c->bad || v != have;
}

/* ---- inputs and command line ---- */

/* The inputs JSON of p without what may change on resume (out_dir, threads). */
static char *inputs_text(const ds_params *p)
{
    ds_params q = *p;
    q.out_dir[0] = '\0';
    q.threads = 0;
    q.quiet = 0;
    out_json j;
    ds_err e;
    out_json_begin(&j);
    out_json_inputs(&j, &q, "inputs");
    char *t = NULL;
    if (out_json_end(&j, &e) == DS_OK)
        t = strdup(out_json_text(&j));
    out_json_free(&j);
    /* one header line: newlines and the indentation after them go */
    size_t k = 0;
    for (size_t i = 0; t && t[i]; i++) {
        if (t[i] == '\n') {
            while (t[i + 1] == ' ')
                i++;
            t[k++] = ' ';
        } else {
            t[k++] = t[i];
        }
    }
    if (t)
        t[k] = '\0';
    return t;
}

/* First member of two JSON texts that differs, as "key" into buf. */
static void first_difference(const char *a, const char *b, char *buf, size_t cap)
{
    size_t i = 0;
    while (a[i] && a[i] == b[i])
        i++;
    size_t k = i;
    while (k > 0 && a[k - 1] != ',' && a[k - 1] != '{')
        k--;
    size_t e = k;
    while (a[e] && a[e] != ',' && a[e] != '}')
        e++;
    snprintf(buf, cap, "%.*s", (int)(e - k > 200 ? 200 : e - k), a + k);
}

typedef struct ck_header {
    char *version, *inputs;
    uint64_t h_drop, h_sheet, h_payload;
    size_t payload;
    int nargs;
    char **args;
} ck_header;

static void header_free(ck_header *h)
{
    free(h->version);
    free(h->inputs);
    for (int i = 0; i < h->nargs; i++)
        free(h->args[i]);
    free(h->args);
    memset(h, 0, sizeof *h);
}

static char *line_after(FILE *f, const char *key)
{
    char *line = NULL;
    size_t cap = 0;
    ssize_t n = getline(&line, &cap, f);
    size_t k = strlen(key);
    if (n <= 0 || strncmp(line, key, k) != 0 || line[k] != ' ') {
        free(line);
        return NULL;
    }
    if (line[n - 1] == '\n')
        line[n - 1] = '\0';
    memmove(line, line + k + 1, strlen(line + k + 1) + 1);
    return line;
}

/* Open DIR/checkpoint.bin and read its header; f stays at the payload. */
static int header_read(const char *dir, FILE **fp, char *path, size_t cap, ck_header *h,
                       ds_err *err)
{
    memset(h, 0, sizeof *h);
    snprintf(path, cap, "%s/%s", dir, CHECKPOINT_FILE);
    FILE *f = fopen(path, "rb");
    if (!f)
        return DS_FAIL(err, DS_EINPUT, "--resume %s: cannot open '%s': %s", dir, path,
                       strerror(errno));
    char *fmt = line_after(f, "format");
    int ok = fmt && strcmp(fmt, CK_FORMAT) == 0;
    free(fmt);
    h->version = ok ? line_after(f, "version") : NULL;
    h->inputs = h->version ? line_after(f, "inputs") : NULL;
    char *s = h->inputs ? line_after(f, "meshes") : NULL;
    ok = s && sscanf(s, "%lx %lx", (unsigned long *)&h->h_drop, (unsigned long *)&h->h_sheet) == 2;
    free(s);
    s = ok ? line_after(f, "args") : NULL;
    ok = s && sscanf(s, "%d", &h->nargs) == 1 && h->nargs > 0 && h->nargs < 1000;
    free(s);
    if (ok) {
        h->args = calloc((size_t)h->nargs, sizeof *h->args);
        ok = h->args != NULL;
        for (int i = 0; ok && i < h->nargs; i++)
            ok = (h->args[i] = line_after(f, "arg")) != NULL;
        if (!ok)
            h->nargs = 0;
    } else {
        h->nargs = 0;
    }
    s = ok ? line_after(f, "state") : NULL; /* for people and scripts only */
    ok = s != NULL;
    free(s);
    s = ok ? line_after(f, "payload") : NULL;
    unsigned long len = 0;
    ok = s && sscanf(s, "%lu %lx", &len, (unsigned long *)&h->h_payload) == 2;
    free(s);
    h->payload = len;
    if (!ok) {
        fclose(f);
        header_free(h);
        return DS_FAIL(err, DS_EINPUT, "%s: not a dropsheet checkpoint (or a damaged one)", path);
    }
    *fp = f;
    return DS_OK;
}

int checkpoint_args(int argc, char **argv, int *nargc, char ***nargv, int *resume, ds_err *err)
{
    *nargc = argc;
    *nargv = argv;
    *resume = 0;
    g_argc = argc - 1;
    g_argv = argv + 1;
    if (argc < 2 || strcmp(argv[1], "run") != 0)
        return DS_OK;
    const char *dir = NULL;
    int at = -1, width = 0;
    for (int i = 2; i < argc; i++) {
        if (strcmp(argv[i], "--resume") == 0) {
            if (i + 1 >= argc || strncmp(argv[i + 1], "--", 2) == 0)
                return DS_FAIL(err, DS_EINPUT, "option --resume: missing value (a run directory)");
            dir = argv[i + 1];
            at = i;
            width = 2;
            break;
        }
        if (strncmp(argv[i], "--resume=", 9) == 0) {
            dir = argv[i] + 9;
            at = i;
            width = 1;
            break;
        }
    }
    if (!dir)
        return DS_OK;
    FILE *f;
    char path[4096];
    ck_header h;
    DS_TRY(header_read(dir, &f, path, sizeof path, &h, err));
    fclose(f);
    int n = 1 + h.nargs + (argc - 2 - width) + 2;
    char **v = calloc((size_t)n + 1, sizeof *v);
    if (!v) {
        header_free(&h);
        return DS_FAIL(err, DS_ENUMERIC, "out of memory");
    }
    int k = 0;
    v[k++] = argv[0];
    for (int i = 0; i < h.nargs; i++) {
        v[k++] = h.args[i]; /* owned by v from here */
        h.args[i] = NULL;
    }
    for (int i = 2; i < argc; i++)
        if (i < at || i >= at + width)
            v[k++] = argv[i];
    v[k++] = "--out";
    v[k++] = (char *)dir;
    int nowned = h.nargs;
    header_free(&h);
    h.nargs = nowned;
    *nargc = k;
    *nargv = v;
    *resume = 1;
    g_owned = h.nargs;
    g_argc = k - 1;
    g_argv = v + 1;
    return DS_OK;
}

void checkpoint_args_free(int argc, char **argv, char **nargv)
{
    if (nargv == argv)
        return;
    for (int i = 1; i <= g_owned; i++) /* the checkpoint's own arguments */
        free(nargv[i]);
    free(nargv);
    (void)argc;
}

/* ---- state ---- */

static int io_sheet(ckio *c, droplet_sim *s)
{
    sheet_sim *sh = s->sheet;
    if (io_size(c, sh ? sh->nv : 0))
        return -1;
    if (!sh)
        return 0;
    size_t n3 = 3 * (size_t)sh->nv;
    sheet_solver *w = &s->solver;
    io(c, sh->x, n3 * sizeof(double));
    IO(c, sh->strain);
    io(c, sh->fixed, n3);
    io(c, s->xsheet_old, n3 * sizeof(double));
    io(c, s->xsheet_inc, 2 * n3 * sizeof(double));
    io(c, s->sheet_inc_dt, sizeof s->sheet_inc_dt);
    io(c, s->fsheet, n3 * sizeof(double));
    IO(c, w->factor_valid);
    io(c, w->frozen_factored, n3);
    if (io_size(c, w->chol.nnz))
        return -1;
    io(c, w->chol.L, 9 * (size_t)w->chol.nnz * sizeof(double));
    io(c, w->chol.D, 9 * (size_t)w->chol.nb * sizeof(double));
    io(c, w->f, n3 * sizeof(double));
    io(c, w->step, n3 * sizeof(double));
    /* the quasi-Newton memory and the Levenberg shift, kept from call to call */
    io(c, w->qn_s, SHEET_QN_PAIRS * n3 * sizeof(double));
    io(c, w->qn_y, SHEET_QN_PAIRS * n3 * sizeof(double));
    io(c, w->qn_rho, SHEET_QN_PAIRS * sizeof(double));
    IO(c, w->qn_count);
    IO(c, w->qn_head);
    IO(c, w->qn_fresh_from);
    IO(c, w->qn_fresh_iters);
    IO(c, w->qn_excess);
    IO(c, w->lm_mu);
    IO(c, w->prof); /* the counts of summary.json go on */
    /* CHOLMOD's factor is not in the block storage (that holds the matrix it
     * factored): factor it again, the same factor bit for bit */
    if (!c->bad && c->reading && w->factor_valid && sparse_chol_restored(&w->chol))
        return -1;
    return c->bad ? -1 : 0;
}

/* Step diagnostics and counters of droplet_sim (restored after the one solve
 * a resume makes to size the enhanced system). */
#define CK_DIAG(X)                                                                            \
    X(double, t) X(double, energy) X(double, volume) X(double, max_speed) X(double, pressure) \
    X(double, rcond) X(double, dt_last) X(double, max_shape_speed) X(double, sheet_energy)   \
    X(double, V0) X(double, t_assembly) X(double, t_factor) X(double, t_other)               \
    X(double, t_sheet) X(long, steps) X(long long, n_eval) X(int, sheet_iterations)          \
    X(int, sheet_substeps) X(int, remeshed_last) X(int, n_remesh)         \
    X(int, retargeted_last) X(int, n_retarget) X(eq_residual, eqr)
#define CK_FIELD(type, f) type f;
typedef struct ck_diag {
    CK_DIAG(CK_FIELD)
} ck_diag;

static void diag_copy(droplet_sim *s, ck_diag *d, int to_sim)
{
#define CK_COPY(type, f)  \
    if (to_sim)           \
        s->f = d->f;      \
    else                  \
        d->f = s->f;
    CK_DIAG(CK_COPY)
#undef CK_COPY
}

/* The enhanced system's solver state: counters, the cost model, the last
 * solution (GMRES starts from it) and the kept factors, double or single. */
static int io_es(ckio *c, enhanced_system *es)
{
    IO(c, es->n_fresh);
    IO(c, es->n_reused);
    IO(c, es->n_solves);
    IO(c, es->gmres_iters);
    IO(c, es->gmres_iters_max);
    IO(c, es->gmres_abandoned);
    IO(c, es->mixed_solves);
    IO(c, es->mixed_corrections);
    IO(c, es->mixed_fallbacks);
    IO(c, es->last_iters);
    IO(c, es->last_fresh);
    IO(c, es->last_corrections);
    IO(c, es->rcond);
    IO(c, es->xnorm);
    IO(c, es->cost_n);
    IO(c, es->t_fresh);
    IO(c, es->t_iter);
    IO(c, es->cost_cycle);
    IO(c, es->cost_last);
    IO(c, es->cost_prev);
    IO(c, es->cost_first);
    IO(c, es->cycle_solves);
    IO(c, es->reuse_skip);
    IO(c, es->reuse_backoff);
    IO(c, es->lu_anorm);
    /* the LU plans this run used (lu_plan.h): a resume repeats them */
    IO(c, es->n_plans);
    IO(c, es->plan_last);
    if (c->bad || es->n_plans < 0 || es->n_plans > ES_PLANS || es->plan_last < -1 ||
        es->plan_last >= ES_PLANS)
        return -1;
    io(c, es->plans, sizeof(lu_plan) * (size_t)es->n_plans);
    int lu_n = es->lu_n, lu_kind = es->lu_kind;
    IO(c, lu_n);
    IO(c, lu_kind);
    if (c->bad || lu_n < 0 || (lu_n > 0 && lu_n != es->n) ||
        (lu_kind != ES_LU_NONE && lu_kind != ES_LU_DOUBLE && lu_kind != ES_LU_SINGLE))
        return -1;
    io(c, es->sol, (size_t)es->n * sizeof(double));
    size_t cap2 = (size_t)es->n_cap * (size_t)es->n_cap;
    if (lu_n > 0 && !es->lu_ipiv && !(es->lu_ipiv = malloc(sizeof(int) * (size_t)es->n_cap)))
        return -1;
    if (lu_n > 0 && lu_kind == ES_LU_DOUBLE) {
        if (!es->LU && !(es->LU = malloc(sizeof(double) * cap2)))
            return -1; /* reading after a solve that kept none */
        io(c, es->LU, (size_t)lu_n * (size_t)lu_n * sizeof(double));
    } else if (lu_n > 0 && lu_kind == ES_LU_SINGLE) {
        if (!es->LUs && !(es->LUs = malloc(sizeof(float) * cap2)))
            return -1;
        io(c, es->LUs, (size_t)lu_n * (size_t)lu_n * sizeof(float));
    }
    if (lu_n > 0)
        io(c, es->lu_ipiv, (size_t)lu_n * sizeof(int));
    es->lu_n = lu_n;
    es->lu_kind = lu_kind;
    return c->bad ? -1 : 0;
}

/* The state before the one solve of a resume (see checkpoint_read). */
static int io_state(ckio *c, droplet_sim *s, ck_diag *d, csv_table *series, run_loop *loop)
{
    size_t n3 = 3 * (size_t)s->drop.nv;
    if (io_size(c, s->drop.nv))
        return -1;
    IO(c, *d);
    io(c, s->x, n3 * sizeof(double));
    io(c, s->u_good, n3 * sizeof(double)); /* the velocities, restored last */
    if (io_sheet(c, s) || io_size(c, series->ncol))
        return -1;
    size_t nrow = series->nrow;
    IO(c, nrow);
    if (c->bad || (c->reading && nrow > (c->n - c->pos) / sizeof(double)))
        return -1;
    if (c->reading) {
        double row[64];
        for (size_t i = 0; i < nrow && series->ncol <= 64 && !c->bad; i++) {
            io(c, row, (size_t)series->ncol * sizeof(double));
            if (!c->bad && csv_table_add_row(series, row, NULL) != DS_OK)
                return -1;
        }
    } else {
        io(c, series->data, nrow * (size_t)series->ncol * sizeof(double));
    }
    IO(c, *loop);
    return c->bad ? -1 : 0;
}

int checkpoint_write(const ds_params *p, const droplet_sim *s, const csv_table *series,
                     const run_loop *loop, ds_err *err)
{
    /* the io functions read and write: nothing of s, series, loop changes here */
    droplet_sim *sw = (droplet_sim *)s;
    run_loop lw = *loop;
    ckio b = {0};
    ck_diag d;
    diag_copy(sw, &d, 0);
    memcpy(sw->u_good, s->u, sizeof(double) * 3 * (size_t)s->drop.nv);
    if (io_state(&b, sw, &d, (csv_table *)series, &lw) || io_es(&b, &sw->es))
        b.bad = 1;
    char *inputs = inputs_text(p);
    if (b.bad || !inputs) {
        free(b.d);
        free(inputs);
        return DS_FAIL(err, DS_ENUMERIC, "out of memory writing the checkpoint");
    }
    out_file f;
    int rc = out_file_open(&f, p->out_dir, CHECKPOINT_FILE, err);
    if (rc == DS_OK) {
        out_file_printf(&f, "format %s\nversion %s\ninputs %s\nmeshes %lx %lx\nargs %d\n",
                        CK_FORMAT, provenance_version(), inputs,
                        (unsigned long)file_hash(p->drop_mesh),
                        (unsigned long)(s->sheet ? file_hash(p->sheet_mesh) : 0), g_argc);
        for (int i = 0; i < g_argc; i++)
            out_file_printf(&f, "arg %s\n", strchr(g_argv[i], '\n') ? "?" : g_argv[i]);
        out_file_printf(&f, "state steps %ld t %.17g\n", s->steps, s->t);
        out_file_printf(&f, "payload %lu %lx\n", (unsigned long)b.n,
                        (unsigned long)fnv1a(FNV0, b.d, b.n));
        out_file_write(&f, b.d, b.n);
        rc = out_file_commit(&f, err);
    }
    free(b.d);
    free(inputs);
    return rc;
}

static int refuse(ds_err *err, const char *path, const char *why, ck_header *h, FILE *f,
                  char *buf)
{
    int rc = DS_FAIL(err, DS_EINPUT, "%s: %s", path, why);
    header_free(h);
    if (f)
        fclose(f);
    free(buf);
    return rc;
}

int checkpoint_read(const ds_params *p, droplet_sim *s, csv_table *series, run_loop *loop,
                    ds_err *err)
{
    FILE *f;
    char path[4096], why[DS_ERRLEN];
    ck_header h;
    DS_TRY(header_read(p->out_dir, &f, path, sizeof path, &h, err));
    if (strcmp(h.version, provenance_version()) != 0) {
        snprintf(why, sizeof why, "written by dropsheet %.100s, this is %.100s: refused",
                 h.version, provenance_version());
        return refuse(err, path, why, &h, f, NULL);
    }
    char *inputs = inputs_text(p);
    if (!inputs || strcmp(inputs, h.inputs) != 0) {
        char a[256] = "?", c[256] = "?";
        if (inputs) {
            first_difference(h.inputs, inputs, a, sizeof a);
            first_difference(inputs, h.inputs, c, sizeof c);
        }
        free(inputs);
        snprintf(why, sizeof why, "written for other inputs (%.200s, now %.200s): refused", a, c);
        return refuse(err, path, why, &h, f, NULL);
    }
    free(inputs);
    if (h.h_drop != file_hash(p->drop_mesh) ||
        (s->sheet && h.h_sheet != file_hash(p->sheet_mesh))) {
        snprintf(why, sizeof why, "the mesh %.200s changed since the checkpoint was written: "
                 "refused", h.h_drop != file_hash(p->drop_mesh) ? p->drop_mesh : p->sheet_mesh);
        return refuse(err, path, why, &h, f, NULL);
    }
    char *buf = malloc(h.payload ? h.payload : 1);
    if (!buf)
        return refuse(err, path, "out of memory", &h, f, NULL);
    size_t got = fread(buf, 1, h.payload, f);
    if (got != h.payload || fgetc(f) != EOF || fnv1a(FNV0, buf, got) != h.h_payload)
        return refuse(err, path, "damaged checkpoint (payload length or hash): refused", &h, f,
                      buf);
    fclose(f);
    f = NULL;
    ckio r = {buf, h.payload, 0, 0, 1, 0};
    size_t n3 = 3 * (size_t)s->drop.nv;
    ck_diag d;
    int bad = io_state(&r, s, &d, series, loop) != 0;
    if (!bad && s->sheet && s->contact.use_ring) {
        /* the ring's reference positions follow the restored line */
        ds_err e = {0};
        bad = sheet_ring_move(s, &e) != DS_OK;
    }
    if (!bad) {
        /* one solve at the restored state sizes the enhanced system; then its
         * kept factors, the velocities and the diagnostics are put back */
        ds_err e = {0};
        bad = droplet_sim_velocities(s, d.dt_last > 0 ? d.dt_last : 1e-3, &e) != DS_OK;
        bad = bad || io_es(&r, &s->es) != 0 || r.pos != r.n;
    }
    if (bad)
        return refuse(err, path, "does not fit this run (sizes differ) or is damaged: refused",
                      &h, NULL, buf);
    memcpy(s->u, s->u_good, n3 * sizeof(double));
    diag_copy(s, &d, 1);
    header_free(&h);
    free(buf);
    return DS_OK;
}
