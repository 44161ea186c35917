/* system.h -- constraints and the enhanced friction system of the paper's
 * Eq. (dynamic_enhanced), solved by a dense LU (double, or single refined in
 * double), or by GMRES preconditioned with the kept factors of an earlier K.
 *
 * The droplet rows G0 u = F + sum_k lambda_k c_k with
 *   G0 = X^{-1}(C_d + Y) + D        (D: contact-line and slip friction, per-vertex 3x3)
 * are multiplied by the deflated single-layer matrix
 *   Xd = X + beta ghat ghat^T,      ghat = grad V / |grad V|,
 * so X^{-1} is never formed (SPEC section 4):
 *   (C_d + Y + Xd D) u + sum_k (Xd c_k) lambda_k = Xd F,   c_k . u = r_k.
 * Why the deflation: X maps the uniform-pressure force (f ~ n, parallel to
 * grad V) to ~0 (int O.n dS = 0), so without it the pressure multiplier's
 * column Xd grad V vanishes and the system is singular.  With it the volume
 * multiplier carries the pressure (the Laplace pressure of a sphere, 2/a)
 * and the factored matrix is well conditioned (rcond is reported).
 *
 * Ordering of unknowns: the 3 nv droplet velocities (vertex-major, x y z),
 * then the constraint multipliers in the order they were added.
 */
#ifndef DS_SYSTEM_H
#define DS_SYSTEM_H

#include "common.h"
#include "lu_plan.h"

/* plans (one per order bucket) a run can hold */
#define ES_PLANS 8

/* Sparse constraint gradients c_k (rows of G_cons^T), CSR. */
typedef struct constraints {
    int m;            /* number of constraints */
    int m_cap, nnz, nnz_cap;
    int *start;       /* m+1 */
    int *idx;         /* nnz indices into the 3nv velocity vector */
    double *val;      /* nnz */
    double *rate;     /* m: prescribed c_k . u (0 for a conserved constraint) */
} constraints;

void constraints_init(constraints *c);
void constraints_clear(constraints *c);
/* Start a new constraint with right-hand side rate; returns its index or -1. */
int constraints_begin(constraints *c, double rate);
/* Append one entry to the constraint begun last; returns 0 or -1 (memory). */
int constraints_push(constraints *c, int idx, double val);
void constraints_free(constraints *c);

/* Kind of the factors kept in an enhanced_system. */
enum { ES_LU_NONE = 0, ES_LU_DOUBLE = 1, ES_LU_SINGLE = 2 };

typedef struct enhanced_system {
    int nu, m, n;     /* velocity unknowns, multipliers, order */
    int n_cap;
    double *K;        /* n*n, equation r in row r (row-major) */
    double *b;        /* n */
    double *sol;      /* n */
    int *ipiv;        /* n */
    double *g;        /* n: the row vector of the deflation's rank-one part (work) */
    int *dlist;       /* nv: vertices whose friction block D is not zero (work) */
    double rcond;     /* reciprocal condition number (inf-norm) of the last factored K,
                       * set by enhanced_system_rcond (not by every solve) */
    double t_assemble, t_factor; /* seconds spent in the last call */
    double t_assemble_sum, t_solve_sum; /* ... summed over all calls */
    long n_solves;
    /* Solver (docs/model.md, "Solving the enhanced system"):
     * lu_mixed = 0: a fresh solve factors K in double (dense_lu_dgetrf);
     * lu_mixed = 1: single-precision factors refined in double to the
     *   backward error REFINE_TOL (dense_lu_mixed_solve), falling back to
     *   the double LU when that fails.
     * reuse != 0: the factors of an earlier K are kept and precondition
     * GMRES on the current K; a solve is accepted only at the same
     * backward error, and K is factored afresh when the cost model says
     * reuse no longer pays (the last reuse cost more than the average
     * solve since the factorisation) or GMRES passes the break-even (its
     * time exceeds that of a fresh factorisation). */
    int reuse, lu_mixed;
    /* lu_mode (LU_MODE_*, include/lu_plan.h; enhanced_system_init: double):
     * auto -- lu_mixed and lu_dgetrf from the planner's plan for the order's
     * bucket (measured once per machine, kept in plans[] and so in the
     * checkpoint); mixed, double (own LU), dgetrf (LAPACKE) -- forced.
     * lu_dgetrf: the double factorisation (and the mixed path's fallback) is
     * LAPACKE dgetrf instead of the own LU. */
    int lu_mode, lu_dgetrf;
    lu_plan plans[ES_PLANS];
    int n_plans, plan_last; /* plans used by this run; index of the last one used */
    int mixed_maxit;  /* corrections allowed to the mixed refinement (default 10;
                       * environment DROPSHEET_MIXED_MAXIT overrides, 0 forces
                       * the fallback: a test hook) */
    int x0_prev;      /* GMRES starts from the last solution (DROPSHEET_GMRES_X0=0: from 0) */
    int trace;        /* environment DROPSHEET_SOLVER_TRACE=1: one line per solve on stderr */
    int k_factored;   /* K holds its own double factors (fresh mode, in place) */
    double *LU;       /* n_cap^2: double factors of the last factored K (column-major K^T) */
    float *LUs;       /* n_cap^2: single factors of it (lu_mixed) */
    int *lu_ipiv;
    int lu_n, lu_kind; /* order and kind (ES_LU_*) of the kept factors; 0: none */
    double lu_anorm;  /* |K|_inf of the factored K */
    double *res;      /* n: residual work */
    double *V, *Z, *H; /* GMRES work: Krylov basis, preconditioned basis, Hessenberg */
    float *fwork;     /* n: single-precision right-hand side */
    double *mwork;    /* dense_lu_mixed_work(n_cap) */
    double xnorm;     /* |x|_inf of the last solution */
    int last_iters;   /* GMRES iterations of the last solve (0: fresh factor) */
    int last_fresh;   /* the last solve factored K */
    int last_corrections; /* refinement corrections of the last mixed fresh solve */
    long n_fresh, n_reused; /* solves with a fresh / a reused factorisation */
    long gmres_iters;  /* over all reusing solves */
    int gmres_iters_max;
    long gmres_abandoned; /* GMRES runs stopped at the break-even (then factored) */
    long mixed_solves, mixed_corrections, mixed_fallbacks;
    /* cost model (enhanced_system_solve): least measured seconds of a fresh
     * solve and of a GMRES iteration at order cost_n; the current cycle
     * (a fresh solve and the reusing solves since): its cost and solves, the
     * costs of its last two reusing solves; the first reusing solve's cost */
    int cost_n;
    double t_fresh, t_iter;
    double cost_cycle, cost_last, cost_prev, cost_first;
    int cycle_solves;
    int reuse_skip, reuse_backoff; /* solves to wait after an abandoned GMRES, and the next wait */
} enhanced_system;

void enhanced_system_init(enhanced_system *s);
void enhanced_system_free(enhanced_system *s);

/* A scalar sparse matrix over vertices (CSR), acting on each of the three
 * velocity components alike (L (x) I_3): the implicit capillary stiffness. */
typedef struct vertex_csr {
    int nv;
    const int *start;   /* nv+1 */
    const int *col;
    const double *val;
    double scale;       /* the matrix used is scale * val */
} vertex_csr;

/* Assemble K and b.  X, Y: (3nv)^2 row-major from stokes_assemble; Cd: 9 per
 * vertex (the jump coefficients c_i as 3x3 blocks); D: 9 per vertex or NULL;
 * L: extra friction-like stiffness (dt times the capillary Laplacian of the
 * semi-implicit step) or NULL; beta: deflation weight; ghat: unit vector
 * (3nv); F: force (3nv).  The droplet rows are
 *   (C_d + Y + Xd (D + L)) u + Xd G_cons lambda = Xd F. */
int enhanced_system_assemble(enhanced_system *s, int nv, const double *X, const double *Y,
                             const double *Cd, const double *D, const vertex_csr *L,
                             double beta, const double *ghat, const double *F,
                             const constraints *c, ds_err *err);

/* Solve K x = b (see the struct for the solver); u (3nv) and lambda (m)
 * receive the solution.  DS_ENUMERIC on a singular matrix or non-finite
 * solution. */
int enhanced_system_solve(enhanced_system *s, double *u, double *lambda, ds_err *err);

/* Reciprocal condition number (inf-norm of K) estimated from the factors of
 * the last factored K (dgecon, or sgecon of single factors); factors the
 * current K when none are kept.  Also stored in s->rcond.  NaN: no matrix. */
double enhanced_system_rcond(enhanced_system *s);

/* "lu_plan": {mode, path, double_path, n, n_bucket, threads, own_s, mixed_s,
 * dgetrf_s, plans, cpu, build, cache} of the last fresh solve's plan (mode
 * and path only when --lu forces one), into j. */
struct out_json;
void lu_plan_json(struct out_json *j, const enhanced_system *s);

/* Jump coefficients from the rigid-mode identity: c_i = -sum_j Y_ij (3x3),
 * so that (C_d + Y) annihilates translations exactly (SPEC section 4). */
void jump_coefficients_from_identity(int nv, const double *Y, double *Cd);

#endif
