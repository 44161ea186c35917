/* sheet_relax.c -- quasi-static equilibrium of the sheet: Newton's method on
 * the sheet free energy with an energy line search (see include/sheet.h and
 * docs/model.md, "Sheet model and protocols").
 *
 * The Newton matrix (element matrices: sheet_hessian.c) is positive
 * semi-definite by construction; prescribed and held components become
 * identity rows.  It is factored by the sparse Cholesky of sparse_chol.h
 * (own or CHOLMOD); if that fails (a singular direction) a Levenberg shift
 * is added.  A step is accepted by an Armijo test on F_sh - f_ext.x, so the
 * energy never rises (beyond rounding, where energy differences are noise
 * and a falling residual decides).  The last factor is kept: the next
 * iterations, also of the next call (the droplet's next step), are
 * quasi-Newton (L-BFGS) steps with it as the initial inverse Hessian, one
 * solve each instead of a factorisation, until a cost rule (qn_step,
 * factor_aged) says a new factor is cheaper. */
#include "sheet_solver.h"

#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

#include "vec3.h"

typedef struct chol_ctx {
    sparse_chol *ch;
    const unsigned char *frozen;
} chol_ctx;

/* Add an element matrix to the factor's storage, without the rows and
 * columns of frozen components. */
static void chol_sink(void *ctx, int nvert, const int *verts, const double *He)
{
    chol_ctx *cc = ctx;
    const int ne = 3 * nvert;
    for (int a = 0; a < nvert; a++)
        for (int b = 0; b < nvert; b++) {
            double blk[9];
            for (int c = 0; c < 3; c++)
                for (int d = 0; d < 3; d++)
                    blk[3 * c + d] = cc->frozen[3 * verts[a] + c] || cc->frozen[3 * verts[b] + d]
                                         ? 0.0
                                         : He[ne * (3 * a + c) + 3 * b + d];
            sparse_chol_add(cc->ch, verts[a], verts[b], blk);
        }
}

/* Newton matrix at x with the Levenberg shift mu on the diagonal; frozen
 * components get identity rows.  Returns the largest diagonal entry. */
static double assemble_newton_matrix(sheet_solver *w, const double *x, double mu)
{
    sheet_sim *s = w->s;
    double t0 = omp_get_wtime();
    sparse_chol_zero(&w->chol);
    chol_ctx ctx = {&w->chol, w->frozen};
    sheet_newton_elements(s, x, w->newton_exact, chol_sink, &ctx);
    double dmax = 0.0;
    for (int v = 0; v < s->nv; v++) {
        double *D = sparse_chol_diag(&w->chol, v);
        for (int c = 0; c < 3; c++) {
            double c_prox = w->prox_c ? w->prox_c[v] : 0.0;
            D[4 * c] = w->frozen[3 * v + c] ? 1.0 : D[4 * c] + mu + c_prox;
            dmax = fmax(dmax, D[4 * c]);
        }
    }
    w->prof.t_assemble += omp_get_wtime() - t0;
    return dmax;
}

void sheet_solver_assemble(sheet_solver *w, const double *x, const double *prox_c)
{
    memcpy(w->frozen, w->s->fixed, (size_t)3 * w->s->nv);
    w->prox_c = prox_c;
    assemble_newton_matrix(w, x, 0.0);
    w->prox_c = NULL;
}

/* ---- set-up: the vertex graph of the Newton matrix ---- */

/* Neighbours of every vertex through a triangle or a bending hinge, CSR. */
static int matrix_graph(const sheet_sim *s, int **start_out, int **adj_out)
{
    const int nv = s->nv, nh = s->model == SHEET_MODEL_SKALAK ? s->bh.nh : 0;
    int *start = calloc((size_t)nv + 1, sizeof *start);
    int *fill = calloc((size_t)nv, sizeof *fill);
    int cap = 6 * s->nt + 2 * nh; /* pairs counted with repetition */
    int *adj = malloc((size_t)cap * sizeof *adj);
    if (!start || !fill || !adj) {
        free(start), free(fill), free(adj);
        return -1;
    }
    for (int pass = 0; pass < 2; pass++) { /* count, then fill */
        for (int t = 0; t < s->nt; t++)
            for (int a = 0; a < 3; a++) {
                int u = s->m.tri[3 * t + a], v = s->m.tri[3 * t + (a + 1) % 3];
                if (pass == 0) {
                    start[u + 1]++, start[v + 1]++;
                } else {
                    adj[start[u] + fill[u]++] = v;
                    adj[start[v] + fill[v]++] = u;
                }
            }
        for (int h = 0; h < nh; h++) {
            int k = s->bh.hinge[4 * h + 2], l = s->bh.hinge[4 * h + 3];
            if (pass == 0) {
                start[k + 1]++, start[l + 1]++;
            } else {
                adj[start[k] + fill[k]++] = l;
                adj[start[l] + fill[l]++] = k;
            }
        }
        if (pass == 0)
            for (int v = 0; v < nv; v++)
                start[v + 1] += start[v];
    }
    free(fill);
    *start_out = start; /* duplicates are harmless to the ordering and analysis */
    *adj_out = adj;
    return 0;
}

void sheet_solver_free(sheet_solver *w)
{
    if (!w)
        return;
    sparse_chol_free(&w->chol);
    free(w->adj_start);
    free(w->adj);
    free(w->step);
    free(w->x_try);
    free(w->f_try);
    free(w->f);
    free(w->frozen);
    free(w->frozen_factored);
    free(w->n_ref);
    free(w->qn_s);
    free(w->qn_y);
    free(w->qn_rho);
    free(w->x_prev);
    free(w->f_prev);
    memset(w, 0, sizeof *w);
}

void sheet_solver_prof_reset(sheet_solver *w)
{
    double t_symbolic = w->prof.t_symbolic; /* the set-up's, kept */
    memset(&w->prof, 0, sizeof w->prof);
    w->prof.t_symbolic = t_symbolic;
}

int sheet_solver_init(sheet_solver *w, sheet_sim *s, int chol_method, ds_err *err)
{
    const size_t n3 = (size_t)3 * s->nv;
    memset(w, 0, sizeof *w);
    w->s = s;
    w->step = malloc(n3 * sizeof *w->step);
    w->x_try = malloc(n3 * sizeof *w->x_try);
    w->f_try = malloc(n3 * sizeof *w->f_try);
    w->f = malloc(n3 * sizeof *w->f);
    w->frozen = malloc(n3);
    w->frozen_factored = malloc(n3);
    w->n_ref = malloc((size_t)3 * s->nt * sizeof *w->n_ref);
    w->qn_s = malloc(SHEET_QN_PAIRS * n3 * sizeof *w->qn_s);
    w->qn_y = malloc(SHEET_QN_PAIRS * n3 * sizeof *w->qn_y);
    w->qn_rho = malloc(SHEET_QN_PAIRS * sizeof *w->qn_rho);
    w->x_prev = malloc(n3 * sizeof *w->x_prev);
    w->f_prev = malloc(n3 * sizeof *w->f_prev);
    if (!w->step || !w->x_try || !w->f_try || !w->f || !w->frozen || !w->frozen_factored ||
        !w->n_ref || !w->qn_s || !w->qn_y || !w->qn_rho || !w->x_prev || !w->f_prev ||
        matrix_graph(s, &w->adj_start, &w->adj)) {
        sheet_solver_free(w);
        return ds_fail(err, DS_ENUMERIC, "sheet_relax: out of memory");
    }
    double t0 = omp_get_wtime();
    if (sparse_chol_init(&w->chol, s->nv, w->adj_start, w->adj, s->x_ref, chol_method)) {
        sheet_solver_free(w);
        return ds_fail(err, DS_ENUMERIC, "sheet_relax: out of memory");
    }
    w->prof.t_symbolic = omp_get_wtime() - t0;
    mesh_tri_normals(&s->m, s->x_ref, w->n_ref, NULL);
    return DS_OK;
}

/* ---- Newton iteration ---- */

sheet_relax_opts sheet_relax_opts_default(void)
{
    sheet_relax_opts o = {1e-8, 0.0, 100, 1, NULL, NULL, 1, NULL, 0.0};
    return o;
}

/* F_sh(x) - f_ext . x over the free components; f gets all sheet forces. */
static double total_energy(sheet_solver *w, const double *x, const double *f_ext, double *f,
                           double *E_sheet)
{
    sheet_sim *s = w->s;
    double E, t0 = omp_get_wtime();
    w->prof.energy_evals++;
    sheet_energy_forces_all(s, x, f, &E);
    *E_sheet = E;
    if (f_ext)
        for (int i = 0; i < 3 * s->nv; i++)
            if (!w->frozen[i])
                E -= f_ext[i] * x[i];
    const double *pc = w->prox_c, *px = w->prox_x;
    if (pc)
        for (int i = 0; i < 3 * s->nv; i++)
            if (!w->frozen[i]) {
                double d = x[i] - px[i];
                E += 0.5 * pc[i / 3] * d * d;
                f[i] -= pc[i / 3] * d;
            }
    w->prof.t_energy += omp_get_wtime() - t0;
    return E;
}

/* Largest net force on a free component. */
static double residual(const sheet_solver *w, const double *f, const double *f_ext)
{
    const sheet_sim *s = w->s;
    double r = 0.0;
    for (int i = 0; i < 3 * s->nv; i++)
        if (!w->frozen[i])
            r = fmax(r, fabs(f[i] + (f_ext ? f_ext[i] : 0.0)));
    return r;
}

static double force_scale(const sheet_solver *w, const double *f, const double *f_ext)
{
    const sheet_sim *s = w->s;
    double sc = 0.0;
    for (int i = 0; i < 3 * s->nv; i++)
        sc = fmax(sc, fmax(fabs(f[i]), f_ext && !w->frozen[i] ? fabs(f_ext[i]) : 0.0));
    return sc;
}

/* Does any triangle turn over (by more than 90 degrees against its
 * reference normal)?  The Skalak energy cannot see a mirrored triangle. */
static int folded(sheet_solver *w, const double *x)
{
    const sheet_sim *s = w->s;
    double t0 = omp_get_wtime();
    int fold = 0;
    for (int t = 0; t < s->nt && !fold; t++) {
        const int *v = s->m.tri + 3 * t;
        double N[3];
        tri_cross_at(v, x, N);
        fold = !(vdot(N, w->n_ref + 3 * t) > 0.0);
    }
    w->prof.t_energy += omp_get_wtime() - t0;
    return fold;
}

/* A new factor of the matrix at s->x for the current mask. */
static void factor_made(sheet_solver *w, const sheet_relax_stats *st)
{
    w->factor_valid = 1;
    memcpy(w->frozen_factored, w->frozen, (size_t)3 * w->s->nv);
    w->qn_fresh_from = st->iterations;
    w->qn_steps = 0;
    w->qn_excess = 0.0;
}

/* The factorisation and the solve, timed. */
static int timed_factor(sheet_solver *w)
{
    double t0 = omp_get_wtime();
    int rc = sparse_chol_factor(&w->chol);
    w->prof.t_factor += omp_get_wtime() - t0;
    return rc;
}

/* Factor the Newton matrix at s->x, with Levenberg shifts if needed.
 * Returns 0 or -1. */
static int factorize(sheet_solver *w, sheet_relax_stats *st)
{
    sheet_sim *s = w->s;
    double mu = 0.0;
    w->factor_valid = 0;
    for (int attempt = 0; attempt < 8; attempt++) {
        double dmax = assemble_newton_matrix(w, s->x, mu);
        st->factorizations++;
        if (timed_factor(w) == 0) {
            factor_made(w, st);
            return 0;
        }
        mu = mu == 0.0 ? 1e-10 * dmax : 100.0 * mu;
        st->shifts++;
    }
    return -1;
}

/* v <- H^-1 v with the current factor (v zero on frozen components). */
static void apply_factor(sheet_solver *w, double *v)
{
    double t0 = omp_get_wtime();
    sparse_chol_solve(&w->chol, v);
    w->prof.t_solve += omp_get_wtime() - t0;
}

/* step = f + f_ext on the free components, 0 on the frozen ones. */
static void net_force(sheet_solver *w, const double *f_ext)
{
    sheet_sim *s = w->s;
    for (int i = 0; i < 3 * s->nv; i++)
        w->step[i] = w->frozen[i] ? 0.0 : w->f[i] + (f_ext ? f_ext[i] : 0.0);
}

/* step = H^-1 (f + f_ext) on the free components, with the current factor. */
static void solve_step(sheet_solver *w, const double *f_ext)
{
    net_force(w, f_ext);
    apply_factor(w, w->step);
}

/* Backtracking line search along w->step from s->x (energy E, residual r),
 * at most max_trials step lengths 1, 1/2, ...  On success s->x, w->f, *E
 * and *r are the accepted point's; returns 0 or -1. */
static int line_search(sheet_solver *w, const double *f_ext, double *E, double *E_sheet, double *r,
                       int max_trials, sheet_relax_stats *st)
{
    sheet_sim *s = w->s;
    const int n3 = 3 * s->nv;
    double slope = 0.0;
    for (int i = 0; i < n3; i++)
        slope += w->step[i] * (w->frozen[i] ? 0.0 : w->f[i] + (f_ext ? f_ext[i] : 0.0));
    double alpha = 1.0;
    for (int bt = 0; bt < max_trials; bt++, alpha *= 0.5) {
        for (int i = 0; i < n3; i++)
            w->x_try[i] = s->x[i] + alpha * w->step[i];
        if (bt > 0)
            st->backtracks++;
        if (folded(w, w->x_try))
            continue;
        double Es, Et = total_energy(w, w->x_try, f_ext, w->f_try, &Es);
        if (!isfinite(Et))
            continue;
        /* energies below this difference are rounding noise */
        double noise = 1e-13 * (fabs(*E) + fabs(*E_sheet)) + 1e-300;
        double r_try = residual(w, w->f_try, f_ext);
        int armijo = Et <= *E - 1e-4 * alpha * slope;
        int flat = fabs(Et - *E) <= noise && r_try < *r;
        if (armijo || flat) {
            st->max_energy_rise = fmax(st->max_energy_rise, Et - *E);
            memcpy(s->x, w->x_try, (size_t)n3 * sizeof *s->x);
            memcpy(w->f, w->f_try, (size_t)n3 * sizeof *w->f);
            *E = Et;
            *E_sheet = Es;
            *r = r_try;
            return 0;
        }
    }
    return -1;
}

/* One Levenberg-Marquardt step on the exact Newton matrix H (element
 * Hessians not projected, indefinite where the sheet is compressed):
 * solve (H + mu I) step = f with the shift mu kept from the last step;
 * while H + mu I is not positive definite, or its step fails the energy
 * test within four halvings, mu grows tenfold (from 1e-8 of the largest
 * diagonal entry); after a full step it shrinks tenfold (to 0 below that
 * floor).  The projected matrix is a safe but stiff model of a slack sheet
 * (its Newton iteration converges linearly there); the shifted exact one
 * is a trust-region model that converges quadratically near the minimum.
 * Returns 0 (a step taken) or -1 (mu outgrew the matrix: mu is reset). */
static int levenberg_step(sheet_solver *w, const double *f_ext, double *E, double *Es, double *r,
                          sheet_relax_stats *st)
{
    sheet_sim *s = w->s;
    for (;;) {
        w->newton_exact = 1;
        double dmax = assemble_newton_matrix(w, s->x, w->lm_mu);
        w->newton_exact = 0;
        double mu_floor = 1e-8 * dmax;
        st->factorizations++;
        w->factor_valid = 0;
        if (timed_factor(w) == 0) {
            factor_made(w, st);
            solve_step(w, f_ext);
            int bt = st->backtracks;
            if (line_search(w, f_ext, E, Es, r, 4, st) == 0) {
                if (st->backtracks == bt) /* a full step: trust the model more */
                    w->lm_mu = w->lm_mu < 10.0 * mu_floor ? 0.0 : 0.1 * w->lm_mu;
                return 0;
            }
            w->factor_valid = 0;
        }
        st->shifts++;
        w->lm_mu = w->lm_mu < mu_floor ? mu_floor : 10.0 * w->lm_mu;
        if (w->lm_mu > dmax) {
            w->lm_mu = 0.0;
            return -1;
        }
    }
}

/* ---- quasi-Newton steps with the kept factor ---- */

/* The assembly of the Newton matrix (element Hessians, their projections,
 * the scatter into the factor's storage) in solves of its factor:
 * measured 10-20 ms against 1.3-2 ms on the coarse sheet. */
#define SHEET_ASSEMBLY_SOLVES 8.0

/* The quasi-Newton vectors (pairs, directions) are zero on the frozen
 * components, so their dot products need no mask. */
static double dot(const sheet_solver *w, const double *a, const double *b)
{
    double d = 0.0;
    for (int i = 0; i < 3 * w->s->nv; i++)
        d += a[i] * b[i];
    return d;
}

/* Remember the point before a step (x_prev, f_prev) ... */
static void qn_mark(sheet_solver *w)
{
    const size_t n3 = (size_t)3 * w->s->nv;
    memcpy(w->x_prev, w->s->x, n3 * sizeof *w->x_prev);
    memcpy(w->f_prev, w->f, n3 * sizeof *w->f_prev);
}

/* ... and after it the secant pair s = x - x_prev, y = f_prev - f (the
 * gradient's change; f_ext cancels), kept if its curvature s.y is positive. */
static void qn_record(sheet_solver *w)
{
    const int n3 = 3 * w->s->nv;
    double *S = w->qn_s + (size_t)w->qn_head * n3, *Y = w->qn_y + (size_t)w->qn_head * n3;
    for (int i = 0; i < n3; i++) {
        S[i] = w->frozen[i] ? 0.0 : w->s->x[i] - w->x_prev[i];
        Y[i] = w->frozen[i] ? 0.0 : w->f_prev[i] - w->f[i];
    }
    double sy = dot(w, S, Y), yy = dot(w, Y, Y);
    if (!(sy > 1e-12 * sqrt(yy * dot(w, S, S))))
        return;
    w->qn_rho[w->qn_head] = 1.0 / sy;
    w->qn_head = (w->qn_head + 1) % SHEET_QN_PAIRS;
    if (w->qn_count < SHEET_QN_PAIRS)
        w->qn_count++;
}

/* What a new factor costs, in solves of it. */
static double factor_worth(const sheet_solver *w)
{
    return sparse_chol_factor_over_solve(&w->chol) + SHEET_ASSEMBLY_SOLVES;
}

/* A call converged without a new factor: its iterations beyond those of
 * the call that made the factor (counted from the factorisation) add up;
 * once that excess is worth a factorisation, the next call makes a new
 * one.  Without this the factor aged until single steps stalled: 4
 * iterations per call after a factorisation, 7-9 twenty calls later. */
static void factor_aged(sheet_solver *w, const sheet_relax_stats *st)
{
    if (st->factorizations > 0) {
        w->qn_fresh_iters = st->iterations - w->qn_fresh_from;
        return;
    }
    w->qn_excess += fmax(0.0, st->iterations - w->qn_fresh_iters);
    if (w->qn_excess > factor_worth(w))
        w->factor_valid = 0;
}

/* step = the L-BFGS direction (two-loop recursion) from the net force,
 * with H^-1 of the kept factor as the initial inverse Hessian. */
static void qn_direction(sheet_solver *w, const double *f_ext)
{
    const int n3 = 3 * w->s->nv, m = w->qn_count;
    double a[SHEET_QN_PAIRS];
    net_force(w, f_ext);
    for (int k = 0; k < m; k++) { /* newest to oldest */
        int j = (w->qn_head - 1 - k + 2 * SHEET_QN_PAIRS) % SHEET_QN_PAIRS;
        const double *S = w->qn_s + (size_t)j * n3, *Y = w->qn_y + (size_t)j * n3;
        a[k] = w->qn_rho[j] * dot(w, S, w->step);
        for (int i = 0; i < n3; i++)
            w->step[i] -= a[k] * Y[i];
    }
    apply_factor(w, w->step);
    for (int k = m - 1; k >= 0; k--) { /* oldest to newest */
        int j = (w->qn_head - 1 - k + 2 * SHEET_QN_PAIRS) % SHEET_QN_PAIRS;
        const double *S = w->qn_s + (size_t)j * n3, *Y = w->qn_y + (size_t)j * n3;
        double b = w->qn_rho[j] * dot(w, Y, w->step);
        for (int i = 0; i < n3; i++)
            w->step[i] += (a[k] - b) * S[i];
    }
}

/* A quasi-Newton step with the kept factor (one solve; before this,
 * chord steps: the factor alone, which converge only linearly, 0.3-0.5 per
 * step on the clamped sheet under the droplet, and were dropped when a step
 * did not halve the residual).  The factor stays in use while the steps
 * converge fast enough to be cheaper than a new one: it is dropped when
 * the line search fails (two trials), when two steps in a row did not cut
 * the residual by 10 % (one may raise it: an L-BFGS step lowers the energy,
 * not always the largest force), or when at the last step's rate the
 * tolerance tol is further away than a factorisation costs in solves (the
 * analysis's flop ratio plus the assembly, ~70 on the coarse sheet) or
 * than 3/4 of the iterations left (max_left: a call must not run out of
 * them; a fresh factor converges in 3-5). */
static void qn_step(sheet_solver *w, const double *f_ext, double tol, int max_left, double *E,
                    double *Es, sheet_relax_stats *st)
{
    double r = residual(w, w->f, f_ext), r_new = r;
    qn_direction(w, f_ext);
    qn_mark(w);
    int ok = line_search(w, f_ext, E, Es, &r_new, 2, st) == 0;
    if (ok) {
        qn_record(w);
        st->iterations++;
        st->chord_steps++;
    }
    double rate = r > 0.0 ? r_new / r : 0.0;
    double worth = fmin(factor_worth(w), 0.75 * max_left);
    w->qn_stall = rate <= 0.9 ? 0 : w->qn_stall + 1;
    if (w->qn_steps++ == 0)
        w->qn_r0 = r;
    /* the rate predicted from all of this call's steps with this factor:
     * L-BFGS accelerates, one step's rate is pessimistic */
    double mean_rate = pow(r_new / w->qn_r0, 1.0 / w->qn_steps);
    if (!ok || w->qn_stall >= 2 ||
        (mean_rate < 1.0 && r_new > tol && log(tol / r_new) / log(mean_rate) > worth))
        w->factor_valid = 0;
}

/* Start from s->x + scale dx (free components) instead of s->x if that has
 * the lower energy and folds no triangle (s->x, w->f, *E, *Es then the
 * guess's).  Returns 1 if taken. */
static int try_guess(sheet_solver *w, const double *dx, double scale, const double *f_ext,
                     double *E, double *Es)
{
    sheet_sim *s = w->s;
    const int n3 = 3 * s->nv;
    for (int i = 0; i < n3; i++)
        w->x_try[i] = s->x[i] + (w->frozen[i] ? 0.0 : scale * dx[i]);
    if (folded(w, w->x_try))
        return 0;
    double Eg_s, Eg = total_energy(w, w->x_try, f_ext, w->f_try, &Eg_s);
    if (!(Eg < *E))
        return 0;
    memcpy(s->x, w->x_try, (size_t)n3 * sizeof *s->x);
    memcpy(w->f, w->f_try, (size_t)n3 * sizeof *w->f);
    *E = Eg;
    *Es = Eg_s;
    return 1;
}

int sheet_relax(sheet_solver *w, const unsigned char *hold, const double *f_ext,
                const sheet_relax_opts *opts, sheet_relax_stats *stats, ds_err *err)
{
    sheet_sim *s = w->s;
    double t0 = omp_get_wtime();
    sheet_relax_opts o = opts ? *opts : sheet_relax_opts_default();
    sheet_relax_stats st = {0};
    st.max_energy_rise = -INFINITY;
    const size_t n3 = (size_t)3 * s->nv;
    for (size_t i = 0; i < n3; i++)
        w->frozen[i] = s->fixed[i] || (hold && hold[i]);
    if (memcmp(w->frozen, w->frozen_factored, n3))
        w->qn_count = w->qn_head = 0; /* secant pairs of another mask */
    w->qn_stall = w->qn_steps = 0;
    w->prox_c = o.prox_x ? o.prox_c : NULL;
    w->prox_x = o.prox_x;
    double Es, E = total_energy(w, s->x, f_ext, w->f, &Es);
    if (o.dx_guess)
        st.guess_taken = try_guess(w, o.dx_guess, o.dx_scale, f_ext, &E, &Es);
    st.energy_start = E;
    int rc = DS_OK, levenberg = o.levenberg;
    for (;;) {
        double r = residual(w, w->f, f_ext);
        st.residual = r;
        st.f_scale = force_scale(w, w->f, f_ext);
        if (!isfinite(r)) {
            rc = ds_fail(err, DS_ENUMERIC, "sheet_relax: non-finite forces");
            break;
        }
        if (r <= fmax(o.atol, o.rtol * st.f_scale)) {
            st.converged = 1;
            break;
        }
        if (st.iterations >= o.max_iter) {
            rc = ds_fail(err, DS_ENUMERIC,
                         "sheet_relax: not converged after %d Newton steps (|f| = %.3g, "
                         "tolerance %.3g)",
                         st.iterations, r, fmax(o.atol, o.rtol * st.f_scale));
            break;
        }
        if (o.reuse_factor && w->factor_valid && !memcmp(w->frozen, w->frozen_factored, n3)) {
            qn_step(w, f_ext, fmax(o.atol, o.rtol * st.f_scale), o.max_iter - st.iterations, &E,
                    &Es, &st);
            continue;
        }
        qn_mark(w);
        if (levenberg) {
            if (levenberg_step(w, f_ext, &E, &Es, &r, &st) == 0) {
                qn_record(w);
                st.iterations++;
                continue;
            }
            levenberg = 0; /* the projected matrix for the rest of this call */
        }
        if (factorize(w, &st) != 0) {
            rc = ds_fail(err, DS_ENUMERIC, "sheet_relax: Newton matrix not factorisable");
            break;
        }
        solve_step(w, f_ext);
        if (line_search(w, f_ext, &E, &Es, &r, 60, &st) != 0) {
            rc = ds_fail(err, DS_ENUMERIC,
                         "sheet_relax: line search found no lower energy (|f| = %.3g)", r);
            break;
        }
        qn_record(w);
        st.iterations++;
    }
    w->prox_c = w->prox_x = NULL;
    if (rc == DS_OK && w->factor_valid)
        factor_aged(w, &st);
    st.energy = E;
    if (st.iterations == 0)
        st.max_energy_rise = 0.0;
    st.wall_s = omp_get_wtime() - t0;
    w->prof.calls++;
    w->prof.iterations += st.iterations;
    w->prof.factorizations += st.factorizations;
    w->prof.chord_steps += st.chord_steps;
    w->prof.backtracks += st.backtracks;
    w->prof.guesses_taken += st.guess_taken;
    w->prof.t_total += st.wall_s;
    if (stats)
        *stats = st;
    return rc;
}
