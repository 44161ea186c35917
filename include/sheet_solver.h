/* sheet_solver.h -- the quasi-static solver of the elastic sheet
 * (src/sheet_relax.c, element matrices src/sheet_hessian.c): Newton's
 * method on the sheet free energy of sheet.h with an energy line search and
 * a block sparse Cholesky factor (sparse_chol.h) kept from call to call.
 * The solver owns its work space; the sheet model (sheet.h) knows nothing
 * of it. */
#ifndef DS_SHEET_SOLVER_H
#define DS_SHEET_SOLVER_H

#include "sheet.h"
#include "sparse_chol.h"

/* Where the solver's time goes, accumulated over its calls (printed by
 * `dropsheet bench`; zero it to start a new account). */
typedef struct sheet_solver_prof {
    long calls, iterations, factorizations, chord_steps, backtracks, guesses_taken;
    long energy_evals;      /* energy + forces (start and line-search trials) */
    double t_total;         /* in sheet_relax */
    double t_assemble;      /* Newton matrix: element Hessians into the factor */
    double t_factor;        /* numeric factorisations */
    double t_solve;         /* triangular solves */
    double t_energy;        /* energy + forces (the gradient), fold checks */
    double t_symbolic;      /* ordering and symbolic analysis (once, at set-up) */
} sheet_solver_prof;

/* Secant pairs of the quasi-Newton steps (sheet_solver.qn_*). */
#define SHEET_QN_PAIRS 8

/* The quasi-static solver of one sheet and its work space (src/sheet_relax.c). */
typedef struct sheet_solver {
    sheet_sim *s;      /* the sheet it solves for (not owned) */
    sparse_chol chol;   /* factor of the Newton matrix */
    int *adj_start;    /* nv+1: vertex graph of the matrix (edges and the */
    int *adj;          /*       opposite vertices of every bending hinge) */
    double *step;      /* 3 nv: Newton step */
    double *x_try;     /* 3 nv: trial positions of the line search */
    double *f_try;     /* 3 nv: forces there */
    double *f;         /* 3 nv: forces at the current point */
    unsigned char *frozen; /* 3 nv: prescribed or held */
    int factor_valid;  /* chol holds a factor that may be reused ... */
    unsigned char *frozen_factored; /* ... for this mask (3 nv) */
    double *n_ref;     /* 3 nt: reference triangle normals (fold check) */
    const double *prox_c, *prox_x; /* implicit-Euler term of the running relaxation */
    int newton_exact;  /* assemble the exact element Hessians (no projection) */
    double lm_mu;      /* Levenberg-Marquardt shift of the exact Newton matrix,
                          kept from call to call (0: plain Newton) */
    /* quasi-Newton steps with the kept factor: L-BFGS whose initial inverse
     * Hessian is the factored Newton matrix, from the secant pairs of the
     * last SHEET_QN_PAIRS accepted steps (kept from call to call) */
    double *qn_s, *qn_y;   /* SHEET_QN_PAIRS x 3 nv: x and -f differences */
    double *qn_rho;        /* SHEET_QN_PAIRS: 1 / (s . y) */
    int qn_count, qn_head; /* pairs held, slot of the next one */
    int qn_stall;          /* steps in a row that cut the residual < 10 % */
    int qn_steps;          /* quasi-Newton steps of this call with this factor, */
    double qn_r0;          /* from this residual */
    int qn_fresh_from;     /* the call's iteration at the factorisation */
    int qn_fresh_iters;    /* iterations of that call after it */
    double qn_excess;      /* iterations of later calls beyond that */
    double *x_prev, *f_prev; /* 3 nv: the point before the last step */
    sheet_solver_prof prof;
} sheet_solver;

/* Set up the work space of the solver of sheet s (kept by pointer: s must
 * outlive w), its Newton matrix factored by chol_method (SPARSE_CHOL_*).
 * DS_OK, or DS_ENUMERIC (out of memory, w freed). */
int sheet_solver_init(sheet_solver *w, sheet_sim *s, int chol_method, ds_err *err);
void sheet_solver_free(sheet_solver *w);
/* Zero the account w->prof, but for the set-up's t_symbolic. */
void sheet_solver_prof_reset(sheet_solver *w);


typedef struct sheet_relax_opts {
    double rtol;       /* |f|_max < rtol f_scale, f_scale = max(|f_ext|_max,
                          largest internal force component incl. reactions) */
    double atol;       /* or |f|_max < atol */
    int max_iter;      /* Newton iterations (quasi-Newton steps included) */
    int reuse_factor;  /* quasi-Newton steps with the last factor first, also
                          the previous call's (same mask); 0: plain Newton */
    /* implicit Euler of the sheet's own friction dynamics (NULL: static):
     * adds sum_v (c_v / 2) |x_v - x_ref,v|^2, c_v = xi_sh A_v / dt, so the
     * result solves xi_sh A (x - x_ref) / dt = f_sheet(x) + f_ext */
    const double *prox_c; /* nv */
    const double *prox_x; /* 3 nv */
    int levenberg;     /* 1: Levenberg-Marquardt steps on the exact Newton
                          matrix first (the projected one if the shift
                          outgrows the matrix); 0: projected Newton only */
    const double *dx_guess; /* 3 nv or NULL: the start s->x + dx_scale dx_guess
                          (free components) is tried first, taken if it has
                          the lower energy and folds no triangle (a warm
                          start: same minimum, same tolerance) */
    double dx_scale;
} sheet_relax_opts;

typedef struct sheet_relax_stats {
    int iterations;        /* steps taken (Newton and quasi-Newton) */
    int factorizations;    /* of the Newton matrix (shifted retries included) */
    int chord_steps;       /* steps with a reused factor (quasi-Newton) */
    int backtracks;        /* step halvings of the line search */
    int shifts;            /* Levenberg shifts needed for the factorisation */
    int guess_taken;       /* opts.dx_guess gave the start */
    int converged;
    double residual;       /* |f|_max over free components at the end */
    double f_scale;
    double energy_start;   /* F_sh - f_ext . x at start and end */
    double energy;
    double max_energy_rise;/* largest increase of an accepted step (<= 0 up
                              to rounding: the line search only descends) */
    double wall_s;
} sheet_relax_stats;

/* rtol 1e-8, atol 0, max_iter 100, reuse_factor 1, static (no prox),
 * levenberg 1, no guess. */
sheet_relax_opts sheet_relax_opts_default(void);

/* Bring the free components of s->x (not prescribed by s->fixed, not held
 * by hold[3 nv] if non-NULL) to mechanical equilibrium under the sheet
 * forces plus the constant external forces f_ext[3 nv] (NULL: none), i.e.
 * minimise F_sh(x) - f_ext . x over them.  opts NULL: defaults; stats may
 * be NULL.  Returns DS_OK, or DS_ENUMERIC if the tolerance is not reached
 * (s->x is then the last accepted, lower-energy state). */
int sheet_relax(sheet_solver *w, const unsigned char *hold, const double *f_ext,
                const sheet_relax_opts *opts, sheet_relax_stats *stats, ds_err *err);

/* The Newton matrix of sheet_relax at x into w->chol, not factored:
 * projected element Hessians, the prescribed components (s->fixed) as
 * identity rows, prox_c[v] (NULL: none) on the diagonal as the implicit
 * step's friction term.  For the tests and benchmarks of the factorisation. */
void sheet_solver_assemble(sheet_solver *w, const double *x, const double *prox_c);

/* The same Newton matrix in the two sparse Cholesky back ends, side by side
 * (src/sheet_chol_pair.c): the sheet of mesh `path` (clamped, d = 0.02) at a
 * fixed droplet-like state x (a dimple under the base, a ridge at r = 1, a
 * radial stretch), with the friction term of the default coarse step.
 * tests/test_cholmod.c checks that they agree, bench/bench_sheet_chol.c
 * times them. */
typedef struct sheet_chol_pair {
    sheet_sim sh;
    sheet_solver w[2]; /* [SPARSE_CHOL_OWN], [SPARSE_CHOL_CHOLMOD] */
    double *prox;      /* nv */
} sheet_chol_pair;
int sheet_chol_pair_open(sheet_chol_pair *q, const char *path, ds_err *err);
/* Assemble the matrix into w[k] (again: the own factor overwrites it). */
void sheet_chol_pair_assemble(sheet_chol_pair *q, int k);
void sheet_chol_pair_close(sheet_chol_pair *q);

/* ---- module internals ---- */

/* Every element matrix of the Newton matrix at x goes to sink: triangles
 * (nvert 3, their corners) and, for the Skalak model, bending hinges
 * (nvert 4, {i, j, k, l}); He is 3 nvert x 3 nvert row-major, components of
 * verts[a] at rows 3a..3a+2 (src/sheet_hessian.c). */
typedef void (*sheet_element_sink)(void *ctx, int nvert, const int *verts, const double *He);
/* exact: the element Hessians as they are (indefinite where compressed, for
 * the Levenberg-Marquardt steps); 0: projected positive semi-definite. */
void sheet_newton_elements(const sheet_sim *s, const double *x, int exact, sheet_element_sink sink,
                           void *ctx);

#endif
