/* output_csv.c -- CSV tables, whole or growing (series.csv, profiles;
 * include/output.h). */
#include "output.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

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

