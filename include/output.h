/* output.h -- the only module that writes files (SPEC section 7).
 *
 * Every file is written atomically: the bytes go to "DIR/.NAME.tmp.PID", every
 * write is checked, the stream is flushed and closed, and only then renamed to
 * "DIR/NAME".  A half-written file therefore never carries the final name; on
 * any failure the temporary file is removed.
 *
 * Status codes (include/common.h):
 *   DS_EINPUT    the output directory cannot be created or is not writable,
 *                a name or path is invalid (exit status 2: the user's --out)
 *   DS_ENUMERIC  a write, flush, close or rename failed after the file was
 *                opened (disk full, file size limit, I/O error), or out of
 *                memory, or non-finite geometry for a VTU file (exit status 3)
 * NAME is a plain file name (no '/'); DIR is created with mkdir -p semantics.
 *
 * Number formats: JSON and CSV use %.17g (doubles round-trip exactly).  JSON
 * writes NaN and infinities as null; CSV writes them as nan, inf, -inf.
 */
#ifndef DS_OUTPUT_H
#define DS_OUTPUT_H

#include <stddef.h>
#include <stdio.h>

#include "common.h"

/* ---- directories and atomic files ---- */

/* Create dir and its parents (mkdir -p); DS_EINPUT if that is impossible. */
int out_mkdir_p(const char *dir, ds_err *err);

/* mkdir -p, then create and remove a probe file, so that an unusable --out
 * is reported (DS_EINPUT) before a long run starts. */
int out_prepare_dir(const char *dir, ds_err *err);

/* An atomic file being written.  Fields are private to output.c. */
typedef struct out_file {
    FILE *fp;
    int failed;          /* a write failed; errno of the first failure in err_no */
    int err_no;
    char tmp[4096];
    char final[4096];
} out_file;

/* Create the directory and open the temporary file of DIR/NAME. */
int out_file_open(out_file *f, const char *dir, const char *name, ds_err *err);

/* printf into the file; failures are remembered and reported by commit. */
void out_file_printf(out_file *f, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* Raw bytes into the file. */
void out_file_write(out_file *f, const void *buf, size_t n);

/* Flush, close and rename to the final name.  On failure the temporary file
 * is removed and DS_ENUMERIC returned with the reason.  f is closed either way. */
int out_file_commit(out_file *f, ds_err *err);

/* Close and remove the temporary file without publishing it. */
void out_file_abort(out_file *f);

/* Write a whole text (a C string) to DIR/NAME atomically. */
int out_text_write(const char *dir, const char *name, const char *text, ds_err *err);

/* ---- JSON (summary.json, bench output) ----
 *
 * Build an object in memory, key by key in the order given, then write it.
 *   out_json j;
 *   out_json_begin(&j);
 *   out_json_str(&j, "protocol", "clamped");
 *   out_json_num(&j, "h_l", h_l);
 *   out_json_inputs(&j, p, "inputs");       -> "inputs": {...} (params_json.h)
 *   if (out_json_end(&j, err) == DS_OK)
 *       rc = out_json_write(&j, dir, "summary.json", err);
 *   out_json_free(&j);
 * The adders never fail loudly: an allocation failure or a nesting mistake is
 * remembered and returned by out_json_end (DS_ENUMERIC).  Keys and strings are
 * escaped ("\\", "\"", control characters). */
#define OUT_JSON_DEPTH 16

typedef struct out_json {
    char *buf;                      /* NUL-terminated text, owned */
    size_t len, cap;
    int depth;                      /* open objects/arrays */
    int count[OUT_JSON_DEPTH];      /* members written at each level */
    int failed;                     /* out of memory or misuse */
    int closed;                     /* out_json_end succeeded */
} out_json;

/* Start the top-level object. */
void out_json_begin(out_json *j);

/* "key": value.  Non-finite numbers become null. */
void out_json_num(out_json *j, const char *key, double v);
void out_json_int(out_json *j, const char *key, long v);
void out_json_str(out_json *j, const char *key, const char *s);
void out_json_bool(out_json *j, const char *key, int b);
void out_json_null(out_json *j, const char *key);

/* "key": [v0, v1, ...] (non-finite entries become null). */
void out_json_nums(out_json *j, const char *key, const double *v, size_t n);

/* "key": { ... } -- members added between the two calls go inside. */
void out_json_object_begin(out_json *j, const char *key);
void out_json_object_end(out_json *j);

/* Close the top-level object; DS_ENUMERIC if any adder failed or an object
 * is still open. */
int out_json_end(out_json *j, ds_err *err);

/* The finished text (after out_json_end), without trailing newline. */
const char *out_json_text(const out_json *j);

/* Write the finished object plus a newline to DIR/NAME atomically. */
int out_json_write(const out_json *j, const char *dir, const char *name, ds_err *err);

/* Print the finished object plus a newline on fp (bench: stdout); DS_ENUMERIC
 * if the stream reports an error. */
int out_json_print(const out_json *j, FILE *fp, ds_err *err);

void out_json_free(out_json *j);

/* ---- CSV (series.csv, profiles) ---- */

/* Write a table of doubles: a header line of ncol names, then nrow lines of
 * ncol values from data (row-major, nrow*ncol), comma separated. */
int out_table_write(const char *dir, const char *name, int ncol, const char *const *names,
                    size_t nrow, const double *data, ds_err *err);

/* A growing table kept in memory (capacity doubles), rewritten atomically at
 * each checkpoint, so series.csv is always a complete table. */
typedef struct csv_table {
    int ncol;
    char **names;     /* ncol copies, owned */
    double *data;     /* nrow*ncol, row-major, owned */
    size_t nrow, cap; /* rows used, rows allocated */
} csv_table;

/* New table with ncol >= 1 named columns (names copied); NULL if out of
 * memory or ncol < 1. */
csv_table *csv_table_new(int ncol, const char *const *names);

/* Append one row of t->ncol values; DS_ENUMERIC if out of memory. */
int csv_table_add_row(csv_table *t, const double *row, ds_err *err);

/* Value at (row, col); NaN outside the table. */
double csv_table_get(const csv_table *t, size_t row, int col);

/* Write the whole table to DIR/NAME atomically (out_table_write). */
int csv_table_write(const csv_table *t, const char *dir, const char *name, ds_err *err);

void csv_table_free(csv_table *t);

/* ---- VTU (VTK XML UnstructuredGrid, ASCII, triangles) ---- */

enum vtu_where { VTU_POINT = 0, VTU_CELL = 1 };

/* One named data array: ncomp = 1 (scalar), 3 (vector) or 9 (tensor, row-
 * major xx xy xz yx ... zz); data holds ncomp values per point (VTU_POINT, nv
 * entries) or per triangle (VTU_CELL, nt entries), interleaved. */
typedef struct vtu_field {
    const char *name;
    int where;
    int ncomp;
    const double *data;
} vtu_field;

/* Write nv points x (3*nv) and nt triangles tri (3*nt, 0-based, VTK cell
 * type 5) with nfield arrays to DIR/NAME (e.g. "drop_0003.vtu").  Points are
 * written with %.17g, field values with %.10g; non-finite field values are
 * written as nan (VTK reads it), so a diagnostic state shows where it broke.
 * DS_EINPUT for bad indices, component counts, names or missing data;
 * DS_ENUMERIC for non-finite coordinates (naming the point) and I/O errors. */
int vtu_write(const char *dir, const char *name, int nv, const double *x, int nt,
              const int *tri, int nfield, const vtu_field *fields, ds_err *err);

/* "PREFIX_NNNN.vtu" into buf (PREFIX e.g. "drop", "sheet"). */
void out_frame_name(char *buf, size_t cap, const char *prefix, int index);

/* ParaView collection DIR/NAME (e.g. "drop.pvd") listing n files with their
 * times, so the series opens as one animated dataset.  A run writes
 * drop.pvd (and sheet.pvd) with its frames and final shape at its end, also
 * when it fails (src/protocol.c, write_collection). */
int out_pvd_write(const char *dir, const char *name, int n, const double *times,
                  const char *const *files, ds_err *err);

#endif
