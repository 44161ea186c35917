/* test_wrinkles.c -- the ripple detector of src/wrinkles.c on the fine
 * sheet mesh with synthetic heights: a smooth profile (radial ridge and
 * the square's m = 4 mode) shows no mesh-scale ripple, an imposed
 * azimuthal ripple of wavelength ~3 edges is measured at its amplitude,
 * and a long wave (m = 6) is not counted as mesh-scale. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mesh.h"
#include "testutil.h"
#include "wrinkles.h"

int main(void)
{
    mesh sh;
    ds_err err = {0};
    if (mesh_read_msh("meshes/sheet_fine.msh", MESH_SHEET, &sh, &err) != DS_OK) {
        check(0, "wrinkles_mesh", "%s", err.msg);
        return test_summary();
    }
    double h = 0;
    for (int e = 0; e < sh.ne; e++) {
        const double *a = sh.x0 + 3 * sh.edge[2 * e], *b = sh.x0 + 3 * sh.edge[2 * e + 1];
        h += hypot(a[0] - b[0], a[1] - b[1]);
    }
    h /= sh.ne;
    double *x = malloc(sizeof(double) * 3 * (size_t)sh.nv);
    const double c[2] = {0, 0}, a = 1.0, r0 = a + h, r1 = a + 5 * h;
    double rm = 0.5 * (r0 + r1);
    int m_short = (int)(2 * M_PI * rm / (3 * h)); /* wavelength ~3 edges */
    double amp[3] = {0, 0.004, 0.004};
    int mode[3] = {0, m_short, 6};
    ripple_report rr[3];
    for (int k = 0; k < 3; k++) {
        memcpy(x, sh.x0, sizeof(double) * 3 * (size_t)sh.nv);
        for (int v = 0; v < sh.nv; v++) {
            double X = x[3 * v], Y = x[3 * v + 1], r = hypot(X, Y), ph = atan2(Y, X);
            /* a ridge at the line decaying outwards, with the square's m = 4 */
            x[3 * v + 2] = 0.05 * exp(-(r - a) / 0.4) * (1 + 0.1 * cos(4 * ph)) +
                           amp[k] * cos(mode[k] * ph);
        }
        sheet_ripples(&sh, x, c, r0, r1, h, &rr[k]);
    }
    check(rr[0].nvert >= 24 && rr[0].amplitude < 0.03 * 0.004, "ripples_smooth_profile_quiet",
          "%d vertices in the annulus, mesh-scale rms %.2e (< 1.2e-4, 3 %% of the test ripple's "
          "rms 2.8e-3), m_cut %d", rr[0].nvert, rr[0].amplitude, rr[0].m_cut);
    double want = 0.004 / sqrt(2.0);
    check(fabs(rr[1].amplitude - want) < 0.15 * want, "ripples_short_wave_measured",
          "m = %d: rms %.3e vs %.3e imposed (within 15 %%)", m_short, rr[1].amplitude, want);
    check(rr[2].amplitude < 0.1 * want && rr[2].smooth_rms > 0.8 * want,
          "ripples_long_wave_not_mesh_scale",
          "m = 6: mesh-scale rms %.2e, long-wave rms %.3e (imposed %.3e)", rr[2].amplitude,
          rr[2].smooth_rms, want);
    free(x);
    mesh_free(&sh);
    return test_summary();
}
