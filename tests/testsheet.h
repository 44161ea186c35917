/* testsheet.h -- shared set-up of the sheet tests (test_sheet_sim.c,
 * test_sheet_relax.c): the shipped sheets with default parameters, a
 * reporting sheet_relax, and a refined sheet made in memory. */
#ifndef DS_TESTSHEET_H
#define DS_TESTSHEET_H

#include "sheet_solver.h"

/* meshes/sheet_coarse.msh (fine = 0) or meshes/sheet_fine.msh (fine = 1) */
const char *testsheet_path(int fine);
const char *testsheet_name(int fine);

/* Default parameters (d = 0.02) for the protocol, lateral condition, sheet. */
ds_params testsheet_params(int protocol, int lateral, int fine);

/* sheet_sim_init on them; on failure a FAIL line and 0. */
int testsheet_open(sheet_sim *s, int protocol, int lateral, int fine);

/* The solver of sheet s, made on first use and kept (warm starts, the kept
 * factor) until testsheet_close(s); NULL (and a FAIL line) if out of memory. */
sheet_solver *testsheet_solver(sheet_sim *s);

/* sheet_relax with the solver of s; on failure a FAIL line naming what, and 0. */
int testsheet_relax(sheet_sim *s, const unsigned char *hold, const double *f_ext,
                    const sheet_relax_opts *o, sheet_relax_stats *st, const char *what);

/* sheet_sim_free and the solver of s, if any. */
void testsheet_close(sheet_sim *s);

/* Hv = H v with H the Newton matrix of sheet_relax at x (projected element
 * Hessians), all components (no mask).  Skalak model: the exact Hessian of
 * F_sh on a flat sheet whose triangles are all stretched; tension model:
 * exact for height variations v of a flat sheet.  Elsewhere a positive
 * semi-definite approximation (element-wise projection, Gauss-Newton
 * bending). */
void testsheet_hessian_times(const sheet_sim *s, const double *x, const double *v, double *Hv);

/* v <- H^-1 v on the free components (0 on the prescribed ones, s->fixed),
 * H the Newton matrix at s->x assembled densely and solved by LAPACK's
 * dposv: a dense oracle of the solver's sparse factor.  0 if H is not
 * positive definite. */
int testsheet_newton_solve(const sheet_sim *s, double *v);

/* The vertex nearest to (X, Y) in the reference. */
int testsheet_nearest_vertex(const sheet_sim *s, double X, double Y);

/* Split every triangle of m in four at the edge midpoints (the way the fine
 * sheet is made from the coarse one) into r; on failure a FAIL line, 0. */
int testsheet_refine(const mesh *m, mesh *r);

#endif
