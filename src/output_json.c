/* output_json.c -- JSON objects built in memory, written atomically
 * (summary.json, bench output; include/output.h). */
#include "output.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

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

