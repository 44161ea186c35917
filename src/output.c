/* output.c -- atomic files, JSON, CSV and VTU writers (see include/output.h). */
#include "output.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

/* ---- directories ---- */

static int mkdir_one(const char *path)
{
    struct stat st;
    if (mkdir(path, 0777) == 0)
        return 0;
    int e = errno;
    if (e == EEXIST && stat(path, &st) == 0 && S_ISDIR(st.st_mode))
        return 0;
    errno = e == EEXIST ? ENOTDIR : e;
    return -1;
}

int out_mkdir_p(const char *dir, ds_err *err)
{
    char path[4096];
    size_t n = strlen(dir);
    if (n == 0)
        return DS_FAIL(err, DS_EINPUT, "output directory: empty path");
    if (n >= sizeof path)
        return DS_FAIL(err, DS_EINPUT, "output directory: path too long");
    memcpy(path, dir, n + 1);
    for (size_t i = 1; i <= n; i++) {
        if (path[i] != '/' && path[i] != '\0')
            continue;
        if (path[i - 1] == '/')
            continue; /* repeated or trailing slash */
        char c = path[i];
        path[i] = '\0';
        int rc = mkdir_one(path);
        path[i] = c;
        if (rc != 0) {
            int e = errno;
            path[i] = '\0';
            return DS_FAIL(err, DS_EINPUT, "output directory '%s': cannot create '%s': %s", dir,
                           path, strerror(e));
        }
    }
    return DS_OK;
}

/* ---- atomic files ---- */

static void remember_failure(out_file *f)
{
    if (!f->failed) {
        f->failed = 1;
        f->err_no = errno ? errno : EIO;
    }
}

int out_file_open(out_file *f, const char *dir, const char *name, ds_err *err)
{
    memset(f, 0, sizeof *f);
    if (!name[0] || strchr(name, '/'))
        return DS_FAIL(err, DS_EINPUT, "output file name '%s' is not a plain file name", name);
    int a = snprintf(f->final, sizeof f->final, "%s/%s", dir, name);
    int b = snprintf(f->tmp, sizeof f->tmp, "%s/.%s.tmp.%ld", dir, name, (long)getpid());
    if (a < 0 || b < 0 || (size_t)a >= sizeof f->final || (size_t)b >= sizeof f->tmp)
        return DS_FAIL(err, DS_EINPUT, "output path '%s/%s' is too long", dir, name);
    /* from here on a failure is the system's (a directory removed, too many
     * open files, disk full) during a run: DS_ENUMERIC, exit status 3 (an
     * unusable --out is found before the run by out_prepare_dir) */
    ds_err e = {0};
    if (out_mkdir_p(dir, &e) != DS_OK)
        return DS_FAIL(err, DS_ENUMERIC, "cannot write '%s': %s", f->final, e.msg);
    f->fp = fopen(f->tmp, "w");
    if (!f->fp)
        return DS_FAIL(err, DS_ENUMERIC, "cannot create '%s' (as '%s'): %s", f->final, f->tmp,
                       strerror(errno));
    return DS_OK;
}

void out_file_printf(out_file *f, const char *fmt, ...)
{
    if (!f->fp || f->failed)
        return;
    va_list ap;
    va_start(ap, fmt);
    errno = 0;
    int rc = vfprintf(f->fp, fmt, ap);
    va_end(ap);
    if (rc < 0)
        remember_failure(f);
}

void out_file_write(out_file *f, const void *buf, size_t n)
{
    if (!f->fp || f->failed || n == 0)
        return;
    errno = 0;
    if (fwrite(buf, 1, n, f->fp) != n)
        remember_failure(f);
}

void out_file_abort(out_file *f)
{
    if (f->fp) {
        fclose(f->fp);
        f->fp = NULL;
    }
    if (f->tmp[0])
        remove(f->tmp);
    f->tmp[0] = '\0';
}

int out_file_commit(out_file *f, ds_err *err)
{
    if (!f->fp)
        return DS_FAIL(err, DS_ENUMERIC, "output file '%s' is not open", f->final);
    errno = 0;
    if (!f->failed && (fflush(f->fp) != 0 || ferror(f->fp)))
        remember_failure(f);
    errno = 0;
    int rc = fclose(f->fp);
    f->fp = NULL;
    if (rc != 0)
        remember_failure(f);
    if (f->failed) {
        int e = f->err_no;
        out_file_abort(f);
        return DS_FAIL(err, DS_ENUMERIC, "writing '%s' failed: %s", f->final, strerror(e));
    }
    if (rename(f->tmp, f->final) != 0) {
        int e = errno;
        out_file_abort(f);
        return DS_FAIL(err, DS_ENUMERIC, "cannot rename to '%s': %s", f->final, strerror(e));
    }
    f->tmp[0] = '\0';
    return DS_OK;
}

int out_text_write(const char *dir, const char *name, const char *text, ds_err *err)
{
    out_file f;
    DS_TRY(out_file_open(&f, dir, name, err));
    out_file_write(&f, text, strlen(text));
    return out_file_commit(&f, err);
}

int out_prepare_dir(const char *dir, ds_err *err)
{
    out_file f;
    DS_TRY(out_mkdir_p(dir, err));
    int rc = out_file_open(&f, dir, "probe", err);
    if (rc == DS_ENUMERIC && err) { /* before the run: the user's --out is unusable */
        char why[DS_ERRLEN];
        memcpy(why, err->msg, sizeof why);
        return DS_FAIL(err, DS_EINPUT, "output directory '%s' is not writable: %s", dir, why);
    }
    DS_TRY(rc);
    out_file_abort(&f);
    return DS_OK;
}

/* ---- JSON ---- */

static void json_reserve(out_json *j, size_t extra)
{
    if (j->failed)
        return;
    if (j->len + extra + 1 <= j->cap)
        return;
    size_t cap = j->cap ? j->cap : 256;
    while (cap < j->len + extra + 1)
        cap *= 2;
    char *b = realloc(j->buf, cap);
    if (!b) {
        j->failed = 1;
        return;
    }
    j->buf = b;
    j->cap = cap;
}

static void json_put(out_json *j, const char *s, size_t n)
{
    json_reserve(j, n);
    if (j->failed)
        return;
    memcpy(j->buf + j->len, s, n);
    j->len += n;
    j->buf[j->len] = '\0';
}

static void json_puts(out_json *j, const char *s) { json_put(j, s, strlen(s)); }

static void json_string(out_json *j, const char *s)
{
    json_puts(j, "\"");
    for (const unsigned char *c = (const unsigned char *)s; *c; c++) {
        char esc[8];
        if (*c == '"' || *c == '\\') {
            esc[0] = '\\';
            esc[1] = (char)*c;
            json_put(j, esc, 2);
        } else if (*c == '\n') {
            json_puts(j, "\\n");
        } else if (*c == '\t') {
            json_puts(j, "\\t");
        } else if (*c < 0x20 || *c == 0x7f) {
            snprintf(esc, sizeof esc, "\\u%04x", *c);
            json_puts(j, esc);
        } else {
            json_put(j, (const char *)c, 1);
        }
    }
    json_puts(j, "\"");
}

static void json_number(out_json *j, double v)
{
    char s[40];
    if (!isfinite(v)) {
        json_puts(j, "null");
        return;
    }
    snprintf(s, sizeof s, "%.17g", v);
    json_puts(j, s);
}

/* Separator, indentation and "key": for the next member of the open object. */
static void json_key(out_json *j, const char *key)
{
    if (j->closed || j->depth < 1) {
        j->failed = 1;
        return;
    }
    json_puts(j, j->count[j->depth - 1]++ ? ",\n" : "\n");
    for (int i = 0; i < j->depth; i++)
        json_puts(j, "  ");
    json_string(j, key);
    json_puts(j, ": ");
}

void out_json_begin(out_json *j)
{
    memset(j, 0, sizeof *j);
    json_puts(j, "{");
    j->depth = 1;
}

void out_json_num(out_json *j, const char *key, double v)
{
    json_key(j, key);
    json_number(j, v);
}

void out_json_int(out_json *j, const char *key, long v)
{
    char s[32];
    snprintf(s, sizeof s, "%ld", v);
    json_key(j, key);
    json_puts(j, s);
}

void out_json_str(out_json *j, const char *key, const char *s)
{
    json_key(j, key);
    json_string(j, s ? s : "");
}

void out_json_bool(out_json *j, const char *key, int b)
{
    json_key(j, key);
    json_puts(j, b ? "true" : "false");
}

void out_json_null(out_json *j, const char *key)
{
    json_key(j, key);
    json_puts(j, "null");
}

void out_json_nums(out_json *j, const char *key, const double *v, size_t n)
{
    json_key(j, key);
    json_puts(j, "[");
    for (size_t i = 0; i < n; i++) {
        if (i)
            json_puts(j, ", ");
        json_number(j, v[i]);
    }
    json_puts(j, "]");
}

void out_json_object_begin(out_json *j, const char *key)
{
    json_key(j, key);
    if (j->depth >= OUT_JSON_DEPTH) {
        j->failed = 1;
        return;
    }
    json_puts(j, "{");
    j->count[j->depth++] = 0;
}

/* Close the innermost object with indentation matching its key. */
static void json_close(out_json *j)
{
    j->depth--;
    if (j->count[j->depth]) {
        json_puts(j, "\n");
        for (int i = 0; i < j->depth; i++)
            json_puts(j, "  ");
    }
    json_puts(j, "}");
}

void out_json_object_end(out_json *j)
{
    if (j->closed || j->depth < 2) {
        j->failed = 1;
        return;
    }
    json_close(j);
}

void out_json_inputs(out_json *j, const ds_params *p, const char *key)
{
    out_json_object_begin(j, key);
    out_json_str(j, "command", p->command == CMD_BENCH ? "bench" : "run");
    out_json_str(j, "protocol", params_protocol_name(p->protocol));
    out_json_num(j, "theta_eq_deg", p->theta_eq_deg);
    out_json_num(j, "thickness", p->thickness);
    out_json_num(j, "strain", p->strain);
    out_json_str(j, "lateral", params_lateral_name(p->lateral));
    out_json_str(j, "grips", p->grips_sliding ? "sliding" : "clamped");
    out_json_num(j, "tension", p->tension);
    out_json_int(j, "mode", p->mode_l);
    out_json_num(j, "amplitude", p->amplitude);
    out_json_str(j, "mesh", p->fine ? "fine" : "coarse");
    out_json_str(j, "drop_mesh", p->drop_mesh);
    out_json_str(j, "sheet_mesh", p->sheet_mesh);
    out_json_num(j, "dt", p->dt);
    out_json_num(j, "t_end", p->t_end);
    out_json_num(j, "t_relax", p->t_relax);
    out_json_num(j, "strain_rate", p->strain_rate);
    out_json_str(j, "scheme", p->explicit_step ? "explicit" : "implicit");
    out_json_str(j, "sheet", p->sheet_static ? "static" : "implicit");
    out_json_str(j, "factor", p->factor_fresh ? "fresh" : "reuse");
    out_json_str(j, "lu", p->lu_mixed ? "mixed" : "double");
    out_json_num(j, "coupling_radius", p->coupling_radius);
    out_json_num(j, "coupling_line", p->coupling_line);
    out_json_str(j, "out_dir", p->out_dir);
    out_json_int(j, "threads", p->threads);
    if (p->command == CMD_BENCH)
        out_json_int(j, "steps", p->steps);
    out_json_num(j, "eta", p->eta);
    out_json_num(j, "slip_length", p->slip_length);
    out_json_num(j, "log_zeta_ls", p->log_zeta_ls);
    out_json_num(j, "xi_sh", p->xi_sh);
    out_json_num(j, "young", p->young);
    out_json_num(j, "poisson", p->poisson);
    out_json_num(j, "n_lens", p->n_lens);
    out_json_num(j, "kS", params_kS(p));
    out_json_num(j, "kA", params_kA(p));
    out_json_num(j, "kb", params_kb(p));
    out_json_object_end(j);
}

int out_json_end(out_json *j, ds_err *err)
{
    if (!j->failed && (j->closed || j->depth != 1))
        j->failed = 1;
    if (!j->failed)
        json_close(j);
    if (j->failed)
        return DS_FAIL(err, DS_ENUMERIC, "JSON object could not be built (out of memory or an "
                       "object left open)");
    j->closed = 1;
    return DS_OK;
}

const char *out_json_text(const out_json *j) { return j->closed ? j->buf : ""; }

int out_json_write(const out_json *j, const char *dir, const char *name, ds_err *err)
{
    if (!j->closed)
        return DS_FAIL(err, DS_ENUMERIC, "JSON for '%s' is not finished", name);
    out_file f;
    DS_TRY(out_file_open(&f, dir, name, err));
    out_file_write(&f, j->buf, j->len);
    out_file_write(&f, "\n", 1);
    return out_file_commit(&f, err);
}

int out_json_print(const out_json *j, FILE *fp, ds_err *err)
{
    if (!j->closed)
        return DS_FAIL(err, DS_ENUMERIC, "JSON object is not finished");
    if (fwrite(j->buf, 1, j->len, fp) != j->len || fputc('\n', fp) == EOF || fflush(fp) != 0)
        return DS_FAIL(err, DS_ENUMERIC, "cannot print JSON: %s", strerror(errno));
    return DS_OK;
}

void out_json_free(out_json *j)
{
    free(j->buf);
    memset(j, 0, sizeof *j);
}

/* ---- CSV ---- */

static void csv_value(out_file *f, double v)
{
    if (isnan(v))
        out_file_printf(f, "nan");
    else if (isinf(v))
        out_file_printf(f, v > 0 ? "inf" : "-inf");
    else
        out_file_printf(f, "%.17g", v);
}

int out_table_write(const char *dir, const char *name, int ncol, const char *const *names,
                    size_t nrow, const double *data, ds_err *err)
{
    if (ncol < 1)
        return DS_FAIL(err, DS_EINPUT, "table '%s' has no columns", name);
    for (int c = 0; c < ncol; c++)
        if (!names[c] || !names[c][0] || strpbrk(names[c], ",\"\n\r"))
            return DS_FAIL(err, DS_EINPUT, "table '%s': column %d has an invalid name", name, c);
    out_file f;
    DS_TRY(out_file_open(&f, dir, name, err));
    for (int c = 0; c < ncol; c++)
        out_file_printf(&f, "%s%s", c ? "," : "", names[c]);
    out_file_printf(&f, "\n");
    for (size_t r = 0; r < nrow && !f.failed; r++) {
        for (int c = 0; c < ncol; c++) {
            if (c)
                out_file_write(&f, ",", 1);
            csv_value(&f, data[r * (size_t)ncol + (size_t)c]);
        }
        out_file_write(&f, "\n", 1);
    }
    return out_file_commit(&f, err);
}

csv_table *csv_table_new(int ncol, const char *const *names)
{
    if (ncol < 1)
        return NULL;
    csv_table *t = calloc(1, sizeof *t);
    if (!t)
        return NULL;
    t->ncol = ncol;
    t->names = calloc((size_t)ncol, sizeof *t->names);
    if (!t->names) {
        free(t);
        return NULL;
    }
    for (int c = 0; c < ncol; c++) {
        const char *s = names[c] ? names[c] : "";
        t->names[c] = malloc(strlen(s) + 1);
        if (!t->names[c]) {
            csv_table_free(t);
            return NULL;
        }
        strcpy(t->names[c], s);
    }
    return t;
}

int csv_table_add_row(csv_table *t, const double *row, ds_err *err)
{
    if (t->nrow == t->cap) {
        size_t cap = t->cap ? 2 * t->cap : 64;
        double *d = realloc(t->data, cap * (size_t)t->ncol * sizeof *d);
        if (!d)
            return DS_FAIL(err, DS_ENUMERIC, "out of memory growing a table to %zu rows", cap);
        t->data = d;
        t->cap = cap;
    }
    memcpy(t->data + t->nrow * (size_t)t->ncol, row, (size_t)t->ncol * sizeof *row);
    t->nrow++;
    return DS_OK;
}

double csv_table_get(const csv_table *t, size_t row, int col)
{
    if (row >= t->nrow || col < 0 || col >= t->ncol)
        return NAN;
    return t->data[row * (size_t)t->ncol + (size_t)col];
}

int csv_table_write(const csv_table *t, const char *dir, const char *name, ds_err *err)
{
    return out_table_write(dir, name, t->ncol, (const char *const *)t->names, t->nrow, t->data,
                           err);
}

void csv_table_free(csv_table *t)
{
    if (!t)
        return;
    if (t->names)
        for (int c = 0; c < t->ncol; c++)
            free(t->names[c]);
    free(t->names);
    free(t->data);
    free(t);
}

/* ---- VTU ---- */

static int xml_safe(const char *s)
{
    if (!s || !s[0])
        return 0;
    for (; *s; s++)
        if (*s == '"' || *s == '<' || *s == '>' || *s == '&' || (unsigned char)*s < 0x20)
            return 0;
    return 1;
}

static int vtu_check_fields(const char *name, int nv, int nt, int nfield, const vtu_field *fl,
                            ds_err *err)
{
    for (int k = 0; k < nfield; k++) {
        const vtu_field *a = &fl[k];
        if (!xml_safe(a->name))
            return DS_FAIL(err, DS_EINPUT, "%s: array %d has an empty or unsafe name", name, k);
        if (a->ncomp != 1 && a->ncomp != 3 && a->ncomp != 9)
            return DS_FAIL(err, DS_EINPUT, "%s: array '%s' has %d components (1, 3 or 9)", name,
                           a->name, a->ncomp);
        if (a->where != VTU_POINT && a->where != VTU_CELL)
            return DS_FAIL(err, DS_EINPUT, "%s: array '%s' is neither point nor cell data", name,
                           a->name);
        if (!a->data && (a->where == VTU_POINT ? nv : nt) > 0)
            return DS_FAIL(err, DS_EINPUT, "%s: array '%s' has no data", name, a->name);
    }
    return DS_OK;
}

static int vtu_check_mesh(const char *name, int nv, const double *x, int nt, const int *tri,
                          ds_err *err)
{
    if (nv < 1 || nt < 0)
        return DS_FAIL(err, DS_EINPUT, "%s: %d points and %d triangles", name, nv, nt);
    for (size_t i = 0; i < 3 * (size_t)nv; i++)
        if (!isfinite(x[i]))
            return DS_FAIL(err, DS_ENUMERIC, "%s: point %zu has a non-finite coordinate", name,
                           i / 3);
    for (size_t i = 0; i < 3 * (size_t)nt; i++)
        if (tri[i] < 0 || tri[i] >= nv)
            return DS_FAIL(err, DS_EINPUT, "%s: triangle %zu refers to point %d of %d", name,
                           i / 3, tri[i], nv);
    return DS_OK;
}

/* Non-finite values are written as nan: VTK's ASCII reader takes "nan" but
 * reads "-inf" as +inf, and a marked blow-up is what a diagnostic needs. */
static void vtu_value(out_file *f, int first, double v)
{
    if (isfinite(v))
        out_file_printf(f, first ? "%.10g" : " %.10g", v);
    else
        out_file_printf(f, first ? "nan" : " nan");
}

static void vtu_array(out_file *f, const vtu_field *a, size_t n)
{
    out_file_printf(f, "        <DataArray type=\"Float64\" Name=\"%s\" NumberOfComponents=\"%d\" "
                    "format=\"ascii\">\n", a->name, a->ncomp);
    for (size_t i = 0; i < n && !f->failed; i++) {
        out_file_printf(f, "          ");
        for (int c = 0; c < a->ncomp; c++)
            vtu_value(f, c == 0, a->data[i * (size_t)a->ncomp + (size_t)c]);
        out_file_printf(f, "\n");
    }
    out_file_printf(f, "        </DataArray>\n");
}

static void vtu_data(out_file *f, int where, size_t n, int nfield, const vtu_field *fl)
{
    const char *tag = where == VTU_POINT ? "PointData" : "CellData";
    out_file_printf(f, "      <%s>\n", tag);
    for (int k = 0; k < nfield; k++)
        if (fl[k].where == where)
            vtu_array(f, &fl[k], n);
    out_file_printf(f, "      </%s>\n", tag);
}

static void vtu_geometry(out_file *f, int nv, const double *x, int nt, const int *tri)
{
    out_file_printf(f, "      <Points>\n        <DataArray type=\"Float64\" "
                    "NumberOfComponents=\"3\" format=\"ascii\">\n");
    for (int i = 0; i < nv && !f->failed; i++)
        out_file_printf(f, "          %.17g %.17g %.17g\n", x[3 * i], x[3 * i + 1], x[3 * i + 2]);
    out_file_printf(f, "        </DataArray>\n      </Points>\n      <Cells>\n");
    out_file_printf(f, "        <DataArray type=\"Int32\" Name=\"connectivity\" "
                    "format=\"ascii\">\n");
    for (int t = 0; t < nt && !f->failed; t++)
        out_file_printf(f, "          %d %d %d\n", tri[3 * t], tri[3 * t + 1], tri[3 * t + 2]);
    out_file_printf(f, "        </DataArray>\n        <DataArray type=\"Int32\" Name=\"offsets\" "
                    "format=\"ascii\">\n");
    for (int t = 0; t < nt && !f->failed; t++)
        out_file_printf(f, "%s%d%s", t % 16 ? " " : "          ", 3 * (t + 1),
                        t % 16 == 15 || t == nt - 1 ? "\n" : "");
    out_file_printf(f, "        </DataArray>\n        <DataArray type=\"UInt8\" Name=\"types\" "
                    "format=\"ascii\">\n");
    for (int t = 0; t < nt && !f->failed; t++)
        out_file_printf(f, "%s5%s", t % 32 ? " " : "          ",
                        t % 32 == 31 || t == nt - 1 ? "\n" : "");
    out_file_printf(f, "        </DataArray>\n      </Cells>\n");
}

int vtu_write(const char *dir, const char *name, int nv, const double *x, int nt,
              const int *tri, int nfield, const vtu_field *fields, ds_err *err)
{
    DS_TRY(vtu_check_mesh(name, nv, x, nt, tri, err));
    DS_TRY(vtu_check_fields(name, nv, nt, nfield, fields, err));
    out_file f;
    DS_TRY(out_file_open(&f, dir, name, err));
    out_file_printf(&f, "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" "
                    "version=\"0.1\" byte_order=\"LittleEndian\">\n  <UnstructuredGrid>\n");
    out_file_printf(&f, "    <Piece NumberOfPoints=\"%d\" NumberOfCells=\"%d\">\n", nv, nt);
    vtu_data(&f, VTU_POINT, (size_t)nv, nfield, fields);
    vtu_data(&f, VTU_CELL, (size_t)nt, nfield, fields);
    vtu_geometry(&f, nv, x, nt, tri);
    out_file_printf(&f, "    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n");
    return out_file_commit(&f, err);
}

void out_frame_name(char *buf, size_t cap, const char *prefix, int index)
{
    snprintf(buf, cap, "%s_%04d.vtu", prefix, index);
}

int out_pvd_write(const char *dir, const char *name, int n, const double *times,
                  const char *const *files, ds_err *err)
{
    for (int i = 0; i < n; i++)
        if (!xml_safe(files[i]) || !isfinite(times[i]))
            return DS_FAIL(err, DS_EINPUT, "%s: entry %d has a bad file name or time", name, i);
    out_file f;
    DS_TRY(out_file_open(&f, dir, name, err));
    out_file_printf(&f, "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n"
                    "  <Collection>\n");
    for (int i = 0; i < n; i++)
        out_file_printf(&f, "    <DataSet timestep=\"%.17g\" part=\"0\" file=\"%s\"/>\n",
                        times[i], files[i]);
    out_file_printf(&f, "  </Collection>\n</VTKFile>\n");
    return out_file_commit(&f, err);
}
