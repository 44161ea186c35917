/* output.c -- directories and atomic files (see include/output.h); the
 * formats on top: output_json.c, output_csv.c, output_vtu.c. */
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
        return DS_FAIL(err, DS_EIO, "cannot write '%s': %s", f->final, e.msg);
    f->fp = fopen(f->tmp, "w");
    if (!f->fp)
        return DS_FAIL(err, DS_EIO, "cannot create '%s' (as '%s'): %s", f->final, f->tmp,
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
        return DS_FAIL(err, DS_EIO, "writing '%s' failed: %s", f->final, strerror(e));
    }
    if (rename(f->tmp, f->final) != 0) {
        int e = errno;
        out_file_abort(f);
        return DS_FAIL(err, DS_EIO, "cannot rename to '%s': %s", f->final, strerror(e));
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
    if (rc == DS_EIO && err) { /* before the run: the user's --out is unusable */
        char why[DS_ERRLEN];
        memcpy(why, err->msg, sizeof why);
        return DS_FAIL(err, DS_EINPUT, "output directory '%s' is not writable: %s", dir, why);
    }
    DS_TRY(rc);
    out_file_abort(&f);
    return DS_OK;
}

