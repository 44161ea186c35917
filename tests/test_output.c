/* test_output.c -- the writers of output.c: well-formed JSON, exact CSV round
 * trip, VTU counts, and atomicity (a failed write never leaves a file with
 * the final name, and never spoils the previous version). */
#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include "output.h"
#include "params_json.h"
#include "progress.h"
#include "testutil.h"

/* ---- file helpers ---- */

static char *slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    size_t cap = 4096, n = 0;
    char *b = malloc(cap);
    size_t got;
    while (b && (got = fread(b + n, 1, cap - n - 1, f)) > 0) {
        n += got;
        if (cap - n - 1 == 0) {
            char *nb = realloc(b, 2 * cap);
            if (!nb) {
                free(b);
                b = NULL;
            }
            b = nb;
            cap *= 2;
        }
    }
    fclose(f);
    if (b)
        b[n] = '\0';
    return b;
}

static int exists(const char *dir, const char *name)
{
    char path[4096];
    struct stat st;
    snprintf(path, sizeof path, "%s/%s", dir, name);
    return stat(path, &st) == 0;
}

/* Entries of dir whose names start with '.' other than . and .. (temp files). */
static int count_hidden(const char *dir)
{
    DIR *d = opendir(dir);
    int n = 0;
    if (!d)
        return 0;
    for (struct dirent *e; (e = readdir(d)) != NULL;)
        if (e->d_name[0] == '.' && strcmp(e->d_name, ".") && strcmp(e->d_name, ".."))
            n++;
    closedir(d);
    return n;
}

static void remove_tree(const char *path)
{
    struct stat st;
    if (lstat(path, &st) != 0)
        return;
    if (S_ISDIR(st.st_mode)) {
        DIR *d = opendir(path);
        for (struct dirent *e; d && (e = readdir(d)) != NULL;) {
            if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, ".."))
                continue;
            char sub[4096];
            snprintf(sub, sizeof sub, "%s/%s", path, e->d_name);
            remove_tree(sub);
        }
        if (d)
            closedir(d);
        rmdir(path);
    } else {
        unlink(path);
    }
}

/* ---- a tiny strict JSON checker (RFC 8259 grammar, no extensions) ---- */

static const char *ws(const char *s)
{
    while (*s == ' ' || *s == '\n' || *s == '\t' || *s == '\r')
        s++;
    return s;
}

static const char *json_value(const char *s, int depth);

static const char *json_string_end(const char *s)
{
    if (*s++ != '"')
        return NULL;
    for (; *s && *s != '"'; s++) {
        if ((unsigned char)*s < 0x20)
            return NULL;
        if (*s == '\\') {
            s++;
            if (*s == 'u') {
                for (int k = 1; k <= 4; k++)
                    if (!strchr("0123456789abcdefABCDEF", s[k]) || !s[k])
                        return NULL;
                s += 4;
            } else if (!*s || !strchr("\"\\/bfnrt", *s)) {
                return NULL;
            }
        }
    }
    return *s == '"' ? s + 1 : NULL;
}

static const char *digits(const char *s)
{
    const char *t = s;
    while (*t >= '0' && *t <= '9')
        t++;
    return t > s ? t : NULL;
}

static const char *json_number_end(const char *s)
{
    if (*s == '-')
        s++;
    if (*s == '0')
        s++;
    else if (!(s = digits(s)))
        return NULL;
    if (*s == '.' && !(s = digits(s + 1)))
        return NULL;
    if (*s == 'e' || *s == 'E') {
        s++;
        if (*s == '+' || *s == '-')
            s++;
        if (!(s = digits(s)))
            return NULL;
    }
    return s;
}

static const char *json_members(const char *s, char close, int depth)
{
    s = ws(s);
    if (*s == close)
        return s + 1;
    for (;;) {
        if (close == '}') {
            if (!(s = json_string_end(ws(s))))
                return NULL;
            s = ws(s);
            if (*s++ != ':')
                return NULL;
        }
        if (!(s = json_value(s, depth + 1)))
            return NULL;
        s = ws(s);
        if (*s == close)
            return s + 1;
        if (*s++ != ',')
            return NULL;
    }
}

static const char *json_value(const char *s, int depth)
{
    if (depth > 64)
        return NULL;
    s = ws(s);
    if (*s == '{')
        return json_members(s + 1, '}', depth);
    if (*s == '[')
        return json_members(s + 1, ']', depth);
    if (*s == '"')
        return json_string_end(s);
    if (!strncmp(s, "true", 4))
        return s + 4;
    if (!strncmp(s, "false", 5))
        return s + 5;
    if (!strncmp(s, "null", 4))
        return s + 4;
    return json_number_end(s);
}

static int json_valid(const char *text)
{
    const char *end = json_value(text, 0);
    return end && *ws(end) == '\0' && ws(text)[0] == '{';
}

/* The number after "key": in text (first occurrence); NaN if absent. */
static double json_get(const char *text, const char *key)
{
    char pat[128];
    snprintf(pat, sizeof pat, "\"%s\": ", key);
    const char *p = strstr(text, pat);
    return p ? strtod(p + strlen(pat), NULL) : NAN;
}

/* ---- JSON ---- */

static void json_is_well_formed(const char *dir)
{
    ds_params p;
    ds_err err = {0};
    params_defaults(&p);
    snprintf(p.drop_mesh, sizeof p.drop_mesh, "meshes/drop \"q\"\\.msh");
    out_json j;
    double arr[4] = {1.0, -0.5, NAN, 3e-300};
    out_json_begin(&j);
    out_json_str(&j, "protocol", "clamped");
    out_json_num(&j, "h_l", 0.1234567890123456789);
    out_json_num(&j, "tiny", 4.9e-324);
    out_json_num(&j, "nan", NAN);
    out_json_num(&j, "inf", -INFINITY);
    out_json_int(&j, "steps", 1234);
    out_json_bool(&j, "converged", 1);
    out_json_str(&j, "note", "tab\there\nnewline \x01 end");
    out_json_nums(&j, "theta", arr, 4);
    out_json_nums(&j, "empty", arr, 0);
    out_json_object_begin(&j, "nothing");
    out_json_object_end(&j);
    out_json_inputs(&j, &p, "inputs");
    int rc = out_json_end(&j, &err);
    const char *t = out_json_text(&j);
    check(rc == DS_OK && json_valid(t), "json_is_well_formed", "rc %d, %zu bytes, checker %s", rc,
          strlen(t), json_valid(t) ? "accepts" : "rejects");
    double h = json_get(t, "h_l"), tiny = json_get(t, "tiny");
    check(h == 0.1234567890123456789 && tiny == 4.9e-324, "json_numbers_round_trip",
          "h_l %.17g, tiny %g", h, tiny);
    check(strstr(t, "\"nan\": null") && strstr(t, "\"inf\": null") &&
              strstr(t, "[1, -0.5, null, 3.0000000000000002e-300]"),
          "json_nonfinite_is_null", "NaN and -inf written as null");
    check(rel_err(json_get(t, "kS"), 1541.6678 * 0.02) < 1e-6 && strstr(t, "\"inputs\": {"),
          "json_inputs_nested", "inputs.kS %.8g", json_get(t, "kS"));

    rc = out_json_write(&j, dir, "summary.json", &err);
    char path[4096];
    snprintf(path, sizeof path, "%s/summary.json", dir);
    char *back = slurp(path);
    check(rc == DS_OK && back && json_valid(back) && count_hidden(dir) == 0,
          "json_written_atomically", "rc %d, file %s, %d temp files left", rc,
          back ? "valid" : "missing", count_hidden(dir));
    free(back);
    out_json_free(&j);

    out_json_begin(&j);
    out_json_object_begin(&j, "open");
    rc = out_json_end(&j, &err);
    check(rc == DS_ENUMERIC, "json_unclosed_object_fails", "rc %d: %s", rc, err.msg);
    out_json_free(&j);
}

/* ---- CSV ---- */

static void csv_round_trip(const char *dir)
{
    const char *names[3] = {"t", "energy", "max_speed"};
    csv_table *t = csv_table_new(3, names);
    ds_err err = {0};
    int rc = DS_OK;
    const size_t nrow = 1000; /* grows past the initial 64 rows several times */
    for (size_t r = 0; r < nrow && rc == DS_OK; r++) {
        double row[3] = {0.001 * (double)r, sin((double)r) * 1e-7, exp(-(double)r)};
        if (r == 7)
            row[2] = NAN;
        rc = csv_table_add_row(t, row, &err);
    }
    if (rc == DS_OK)
        rc = csv_table_write(t, dir, "series.csv", &err);
    char path[4096];
    snprintf(path, sizeof path, "%s/series.csv", dir);
    char *text = slurp(path);
    size_t rows = 0, exact = 0;
    int header = text && !strncmp(text, "t,energy,max_speed\n", 19);
    for (char *s = text ? strchr(text, '\n') : NULL; s && s[1]; s = strchr(s + 1, '\n')) {
        char *c = s + 1;
        int ok = 1;
        for (int k = 0; k < 3; k++) {
            double v = strtod(c, &c);
            double want = csv_table_get(t, rows, k);
            ok &= (v == want) || (isnan(v) && isnan(want));
            ok &= *c == (k < 2 ? ',' : '\n');
            c++;
        }
        exact += (size_t)ok;
        rows++;
    }
    check(rc == DS_OK && header && rows == nrow && exact == nrow && count_hidden(dir) == 0,
          "csv_round_trip", "rc %d, header %d, %zu rows read, %zu exact of %zu", rc, header, rows,
          exact, nrow);
    free(text);
    csv_table_free(t);

    const char *pn[2] = {"r", "T_rr"};
    double prof[4] = {0.5, 1.25, 1.5, -0.75};
    rc = out_table_write(dir, "stress_profile.csv", 2, pn, 2, prof, &err);
    snprintf(path, sizeof path, "%s/stress_profile.csv", dir);
    text = slurp(path);
    check(rc == DS_OK && text && !strcmp(text, "r,T_rr\n0.5,1.25\n1.5,-0.75\n"), "text_table",
          "rc %d, %zu bytes as expected: r,T_rr / 0.5,1.25 / 1.5,-0.75", rc,
          text ? strlen(text) : 0);
    free(text);
}

/* ---- VTU ---- */

static int count_str(const char *s, const char *pat)
{
    int n = 0;
    for (const char *p = strstr(s, pat); p; p = strstr(p + 1, pat))
        n++;
    return n;
}

/* Numbers between the first '>' after the array named name and the next '<'. */
static int array_count(const char *text, const char *name, double *sum)
{
    char pat[128];
    snprintf(pat, sizeof pat, "Name=\"%s\"", name);
    const char *p = strstr(text, pat);
    if (!p || !(p = strchr(p, '>')))
        return -1;
    p++;
    int n = 0;
    *sum = 0.0;
    for (;;) {
        char *e;
        double v = strtod(p, &e);
        if (e == p)
            break;
        *sum += v;
        n++;
        p = e;
    }
    return *p == '<' || (*ws(p) == '<') ? n : -1;
}

static void vtu_has_right_counts(const char *dir)
{
    /* Unit square in two triangles, plus a point far away (unused point). */
    double x[15] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 5, 5, 5};
    int tri[6] = {0, 1, 2, 0, 2, 3};
    double uz[5] = {0.1, 0.2, 0.3, 0.4, 0.5}, vel[15], stress[18];
    for (int i = 0; i < 15; i++)
        vel[i] = (double)i;
    for (int i = 0; i < 18; i++)
        stress[i] = 1.0;
    vtu_field f[3] = {{"uz", VTU_POINT, 1, uz},
                      {"velocity", VTU_POINT, 3, vel},
                      {"stress", VTU_CELL, 9, stress}};
    ds_err err = {0};
    int rc = vtu_write(dir, "sheet_0001.vtu", 5, x, 2, tri, 3, f, &err);
    char path[4096];
    snprintf(path, sizeof path, "%s/sheet_0001.vtu", dir);
    char *t = slurp(path);
    double s_uz = 0, s_vel = 0, s_str = 0, s_con = 0, s_off = 0, s_typ = 0;
    int ok = rc == DS_OK && t && strstr(t, "NumberOfPoints=\"5\" NumberOfCells=\"2\"");
    ok = ok && array_count(t, "uz", &s_uz) == 5 && array_count(t, "velocity", &s_vel) == 15 &&
         array_count(t, "stress", &s_str) == 18 && array_count(t, "connectivity", &s_con) == 6 &&
         array_count(t, "offsets", &s_off) == 2 && array_count(t, "types", &s_typ) == 2;
    check(ok && fabs(s_uz - 1.5) < 1e-12 && s_vel == 105.0 && s_str == 18.0 && s_con == 8.0 &&
              s_off == 9.0 && s_typ == 10.0,
          "vtu_has_right_counts", "rc %d, sums uz %g vel %g stress %g conn %g offsets %g types %g",
          rc, s_uz, s_vel, s_str, s_con, s_off, s_typ);
    check(t && count_str(t, "<DataArray") == count_str(t, "</DataArray>") &&
              count_str(t, "<DataArray") == 7 && count_str(t, "<PointData>") == 1 &&
              count_str(t, "<CellData>") == 1 && strstr(t, "</VTKFile>\n"),
          "vtu_tags_balanced", "%d DataArray elements", t ? count_str(t, "<DataArray") : -1);
    free(t);

    int bad[6] = {0, 1, 2, 0, 2, 5};
    rc = vtu_write(dir, "bad.vtu", 5, x, 2, bad, 0, NULL, &err);
    check(rc == DS_EINPUT && !exists(dir, "bad.vtu"), "vtu_bad_index_rejected", "rc %d: %s", rc,
          err.msg);
    x[4] = NAN;
    rc = vtu_write(dir, "nan.vtu", 5, x, 2, tri, 1, f, &err);
    check(rc == DS_ENUMERIC && !exists(dir, "nan.vtu") && strstr(err.msg, "point 1"),
          "vtu_nan_point_rejected", "rc %d: %s", rc, err.msg);
    x[4] = 0.0;
    uz[2] = NAN;
    uz[3] = -INFINITY;
    rc = vtu_write(dir, "nanfield.vtu", 5, x, 2, tri, 1, f, &err);
    snprintf(path, sizeof path, "%s/nanfield.vtu", dir);
    t = slurp(path);
    check(rc == DS_OK && t && strstr(t, "0.2\n          nan\n          nan\n"),
          "vtu_nonfinite_field_is_nan", "rc %d", rc);
    free(t);

    char names[2][32];
    const char *files[2] = {names[0], names[1]};
    double times[2] = {0.0, 0.5};
    out_frame_name(names[0], sizeof names[0], "sheet", 0);
    out_frame_name(names[1], sizeof names[1], "sheet", 1);
    rc = out_pvd_write(dir, "sheet.pvd", 2, times, files, &err);
    snprintf(path, sizeof path, "%s/sheet.pvd", dir);
    t = slurp(path);
    check(rc == DS_OK && t && strstr(t, "file=\"sheet_0001.vtu\"") &&
              count_str(t, "<DataSet") == 2,
          "pvd_lists_frames", "rc %d, %s", rc, names[1]);
    free(t);
}

/* ---- atomicity and failures ---- */

static void unwritable_dir_fails_cleanly(const char *dir)
{
    ds_err err = {0};
    /* A regular file as a path component: mkdir -p is impossible even for root. */
    int rc = out_text_write(dir, "blocker", "x\n", &err);
    char sub[4096];
    snprintf(sub, sizeof sub, "%s/blocker/run", dir);
    rc = rc == DS_OK ? out_text_write(sub, "summary.json", "{}\n", &err) : -1;
    /* during a run that is a run-time failure (exit 3); before it, out_prepare_dir: 2 */
    check(rc == DS_EIO && !exists(sub, "summary.json") && strstr(err.msg, "summary.json") &&
              strstr(err.msg, "Not a directory"),
          "unwritable_dir_fails_cleanly",
          "rc %d: %s", rc, err.msg);
    rc = out_prepare_dir(sub, &err);
    check(rc == DS_EINPUT, "prepare_dir_rejects", "rc %d: %s", rc, err.msg);

    /* The final name is taken by a directory: rename fails, the temp file goes. */
    snprintf(sub, sizeof sub, "%s/taken", dir);
    char occupied[sizeof sub + 16];
    snprintf(occupied, sizeof occupied, "%s/series.csv", sub);
    rc = out_mkdir_p(occupied, &err);
    int rc2 = out_text_write(sub, "series.csv", "t\n1\n", &err);
    check(rc == DS_OK && rc2 == DS_EIO && count_hidden(sub) == 0, "rename_failure_cleans_up",
          "rc %d, %d temp files left: %s", rc2, count_hidden(sub), err.msg);

    snprintf(sub, sizeof sub, "%s/a/b//c/", dir);
    rc = out_prepare_dir(sub, &err);
    snprintf(sub, sizeof sub, "%s/a/b", dir);
    check(rc == DS_OK && exists(sub, "c") && count_hidden(sub) == 0, "mkdir_p_nested", "rc %d",
          rc);
}

/* A file size limit makes writes fail like a full disk (EFBIG, SIGXFSZ ignored). */
static void full_disk_keeps_previous_file(const char *dir)
{
    ds_err err = {0};
    const char *names[1] = {"v"};
    csv_table *t = csv_table_new(1, names);
    double v = 1.0;
    csv_table_add_row(t, &v, &err);
    int rc0 = csv_table_write(t, dir, "full.csv", &err);
    for (int r = 0; r < 20000; r++) {
        v = (double)r / 7.0;
        csv_table_add_row(t, &v, &err);
    }
    struct rlimit old, lim;
    getrlimit(RLIMIT_FSIZE, &old);
    lim = old;
    lim.rlim_cur = 4096;
    void (*prev)(int) = signal(SIGXFSZ, SIG_IGN);
    int set = setrlimit(RLIMIT_FSIZE, &lim) == 0;
    int rc = csv_table_write(t, dir, "full.csv", &err);
    setrlimit(RLIMIT_FSIZE, &old);
    signal(SIGXFSZ, prev);
    char path[4096];
    snprintf(path, sizeof path, "%s/full.csv", dir);
    char *text = slurp(path);
    check(set && rc0 == DS_OK && rc == DS_EIO && text && !strcmp(text, "v\n1\n") &&
              count_hidden(dir) == 0,
          "full_disk_keeps_previous_file", "rc %d, old file %s, %d temp files: %s", rc,
          text && !strcmp(text, "v\n1\n") ? "intact" : "damaged", count_hidden(dir), err.msg);
    free(text);
    csv_table_free(t);
}

static void progress_stays_silent(void)
{
    progress pr;
    progress_init(&pr, 1, 0.0, 1.0);
    int quiet_off = !pr.enabled;
    progress_init(&pr, 0, 0.0, 1.0);
    int tty = isatty(fileno(stderr));
    char line[160];
    progress_format(line, sizeof line, 42, 0.25, -1.5, 0.003, 0.0, 1.0, 10.0);
    check(quiet_off && pr.enabled == tty &&
              !strcmp(line, "step 42  t=0.25  E=-1.5  max|v|=0.003  ETA 30s"),
          "progress_line", "quiet disabled %d, enabled %d on tty %d, \"%s\"", quiet_off,
          pr.enabled, tty, line);
    progress_finish(&pr, 42, 0.25, -1.5, 0.003);
}

int main(int argc, char **argv)
{
    const char *base = getenv("TMPDIR");
    char self[2048] = ".", tmpl[4096];
    if (argc > 0 && strrchr(argv[0], '/')) {
        snprintf(self, sizeof self, "%s", argv[0]);
        *strrchr(self, '/') = '\0';
    }
    snprintf(tmpl, sizeof tmpl, "%s/ds_test_output_XXXXXX", base && *base ? base : self);
    char *dir = mkdtemp(tmpl);
    if (!check(dir != NULL, "temp_dir", "%s", strerror(errno)))
        return test_summary();
    json_is_well_formed(dir);
    csv_round_trip(dir);
    vtu_has_right_counts(dir);
    unwritable_dir_fails_cleanly(dir);
    full_disk_keeps_previous_file(dir);
    progress_stays_silent();
    remove_tree(dir);
    return test_summary();
}
