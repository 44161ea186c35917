/* wrinkles.h -- mesh-scale ripples of the sheet next to the contact line.
 *
 * The clamped scene puts the sheet just outside the contact line under
 * hoop compression (T_phiphi < 0), and with bending this weak it can wrinkle
 * at the scale of the mesh (issue: the elastic sheet).  The detector looks
 * at an annulus outside the line: it removes the smooth radial profile (a
 * least-squares fit: quadratic in r times the azimuthal modes of every
 * wavelength longer than 4 sheet edges) and measures the rms of what is
 * left: the mesh-scale ripple amplitude. */
#ifndef DS_WRINKLES_H
#define DS_WRINKLES_H

#include "mesh.h"

typedef struct ripple_report {
    double r_in, r_out;   /* the annulus about centre (xy) */
    int nvert;            /* sheet vertices in it */
    int m_cut;            /* modes m >= m_cut count as mesh-scale */
    double amplitude;     /* rms of the mesh-scale residual (length) */
    double smooth_rms;    /* rms of the long-wave part 5 <= m < m_cut */
    double z_span;        /* max - min height in the annulus (the smooth scale) */
} ripple_report;

/* Ripples of the sheet at positions xs in the annulus r_in < r < r_out about
 * centre (xy), for a sheet of mean edge length h.  Returns 0, or 1 when the
 * annulus holds too few vertices to tell (fewer than twice the fit's terms). */
int sheet_ripples(const mesh *sheet, const double *xs, const double centre[2], double r_in,
                  double r_out, double h, ripple_report *out);

#endif
