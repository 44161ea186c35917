/* output_vtu.c -- VTU frames (VTK XML UnstructuredGrid) and their ParaView
 * collection (.pvd; include/output.h). */
#include "output.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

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
