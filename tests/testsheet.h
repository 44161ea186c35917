/* testsheet.h -- shared set-up of the sheet tests (test_sheet_sim.c,
 * test_sheet_relax.c): the shipped sheets with default parameters, a
 * reporting sheet_relax, and a refined sheet made in memory. */
#ifndef DS_TESTSHEET_H
#define DS_TESTSHEET_H

#include "sheet.h"

/* meshes/sheet_coarse.msh (fine = 0) or meshes/sheet_fine.msh (fine = 1) */
const char *testsheet_path(int fine);
const char *testsheet_name(int fine);

/* Default parameters (d = 0.02) for the protocol, lateral condition, sheet. */
ds_params testsheet_params(int protocol, int lateral, int fine);

/* sheet_sim_init on them; on failure a FAIL line and 0. */
int testsheet_open(sheet_sim *s, int protocol, int lateral, int fine);

/* sheet_relax; on failure a FAIL line naming what, and 0. */
int testsheet_relax(sheet_sim *s, const unsigned char *hold, const double *f_ext,
                    const sheet_relax_opts *o, sheet_relax_stats *st, const char *what);

/* The vertex nearest to (X, Y) in the reference. */
int testsheet_nearest_vertex(const sheet_sim *s, double X, double Y);

/* Split every triangle of m in four at the edge midpoints (the way the fine
 * sheet is made from the coarse one) into r; on failure a FAIL line, 0. */
int testsheet_refine(const mesh *m, mesh *r);

#endif
