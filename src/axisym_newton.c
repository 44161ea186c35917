/* axisym_newton.c -- the stationarity conditions of the discrete energy
 * under its constraints, solved by Newton on the bordered (KKT) system with
 * a Levenberg-Marquardt safeguard (include/axisym.h; docs/axisym.md,
 * "Newton and the certificate").
 *
 * Lagrangian L = F(x) + sum_i lambda_i c_i(x), c_0 = V - V0 (lambda_0 is
 * minus the pressure):
 *   [ H_L + mu I  J^T ] [dx]     [grad_x L]
 *   [ J           0   ] [dl] = - [   c    ],
 * solved dense (LAPACKE dgesv), with a backtracking line search on
 * |grad_x L|^2 + |c|^2 that also rejects states the parametrisation
 * cannot carry. */
#include "axisym.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>


/* c_i - target_i: the volume's target is V0, the others' are in the terms. */
static double constraint_value(const ax_model *M, int i, const double *x, double *g, double *H,
                               double hs)
{
    double c = ax_functional_eval(&M->cons[i], x, M->n, g, H, hs);
    return i == 0 ? c - M->sc.V0 : c;
}

/* grad_x L into gl, c into c, the constraint gradients into J (m x n) and
 * H_L into H when non-NULL; *fscale (if non-NULL) = max(1, max |grad F|),
 * the force scale of the stopping test.  Returns |grad_x L|^2 + |c|^2. */
static double kkt_residual(const ax_model *M, const double *x, const double *lam, double *gl,
                           double *c, double *J, double *H, double *fscale)
{
    const int n = M->n, m = M->m;
    memset(gl, 0, sizeof(double) * n);
    if (H)
        memset(H, 0, sizeof(double) * n * n);
    ax_functional_eval(&M->energy, x, n, gl, H, 1.0);
    if (fscale) {
        *fscale = 1.0;
        for (int j = 0; j < n; j++)
            *fscale = fmax(*fscale, fabs(gl[j]));
    }
    double phi = 0.0;
    for (int i = 0; i < m; i++) {
        double *Ji = J + (size_t)i * n;
        memset(Ji, 0, sizeof(double) * n);
        c[i] = constraint_value(M, i, x, Ji, H, lam[i]);
        for (int j = 0; j < n; j++)
            gl[j] += lam[i] * Ji[j];
        phi += c[i] * c[i];
    }
    for (int j = 0; j < n; j++)
        phi += gl[j] * gl[j];
    return phi;
}

/* States the parametrisation cannot carry: a ray of the cap through the
 * centre, a cap that folds over, a sheet that reaches the axis or the rim. */
static int admissible(const ax_model *M, const double *x)
{
    if (!(x[M->o_ac] > 0.0 && x[M->o_ac] < M_PI))
        return 0;
    for (int j = 0; j < M->cap.n; j++)
        if (!(x[M->o_rho + j] > 0.0))
            return 0;
    if (M->o_a >= 0 && !(x[M->o_a] > 0.0 && x[M->o_a] < M->sc.R))
        return 0;
    if (M->sc.kind == AX_SKALAK)
        for (int j = 0; j < M->in.n; j++)
            if (!(x[M->o_in1 + j] > 0.0))
                return 0;
    return 1;
}

static double max_abs(const double *v, int n)
{
    double a = 0.0;
    for (int i = 0; i < n; i++)
        a = fmax(a, fabs(v[i]));
    return a;
}

/* Least-squares multipliers for the state: J J^T lambda = -J grad F. */
static void initial_multipliers(ax_model *M, double *gl, double *c, double *J)
{
    const int n = M->n, m = M->m;
    double zero[AX_CMAX] = {0}, A[AX_CMAX * AX_CMAX], b[AX_CMAX];
    kkt_residual(M, M->x, zero, gl, c, J, NULL, NULL);
    for (int i = 0; i < m; i++) {
        b[i] = 0.0;
        for (int j = 0; j < n; j++)
            b[i] -= J[(size_t)i * n + j] * gl[j];
        for (int k = 0; k < m; k++) {
            double s = 0.0;
            for (int j = 0; j < n; j++)
                s += J[(size_t)i * n + j] * J[(size_t)k * n + j];
            A[i * m + k] = s;
        }
    }
    lapack_int ipiv[AX_CMAX];
    if (LAPACKE_dgesv(LAPACK_ROW_MAJOR, m, 1, A, m, ipiv, b, 1) == 0)
        memcpy(M->lambda, b, sizeof(double) * m);
}

/* Solve [H + mu I, J^T; J, 0] [dx; dl] = -[gl; c] into rhs (n + m). */
static int bordered_solve(int n, int m, const double *H, const double *J, const double *gl,
                          const double *c, double mu, double *K, double *rhs, lapack_int *ipiv)
{
    const int N = n + m;
    for (int i = 0; i < N; i++)
        for (int j = 0; j < N; j++) {
            double v = 0.0;
            if (i < n && j < n)
                v = H[(size_t)i * n + j] + (i == j ? mu : 0.0);
            else if (i < n && j >= n)
                v = J[(size_t)(j - n) * n + i];
            else if (i >= n && j < n)
                v = J[(size_t)(i - n) * n + j];
            K[(size_t)i * N + j] = v;
        }
    for (int i = 0; i < n; i++)
        rhs[i] = -gl[i];
    for (int i = 0; i < m; i++)
        rhs[n + i] = -c[i];
    return LAPACKE_dgesv(LAPACK_ROW_MAJOR, N, 1, K, N, ipiv, rhs, 1) == 0;
}

/* Levenberg-Marquardt steps on the KKT system: the step of H + mu I (mu
 * from 0, tenfold up while no step of up to AX_LS halvings lowers the
 * residual, tenfold down after each accepted step).  A flat sheet with
 * little tension has almost no out-of-plane stiffness: its Newton step is
 * far outside the region where the linearisation holds, and mu keeps it
 * in; near the solution mu = 0 and the iteration is Newton's. */
#define AX_LS 4
#define AX_MU0 1e-8

int ax_newton(ax_model *M, ds_err *err)
{
    const int n = M->n, m = M->m, N = n + m;
    double *H = malloc(sizeof(double) * n * n), *K = malloc(sizeof(double) * N * N);
    double *gl = malloc(sizeof(double) * n), *J = malloc(sizeof(double) * m * n);
    double *rhs = malloc(sizeof(double) * N), *xt = malloc(sizeof(double) * n);
    double *glt = malloc(sizeof(double) * n), *Jt = malloc(sizeof(double) * m * n);
    lapack_int *ipiv = malloc(sizeof(lapack_int) * N);
    double c[AX_CMAX], ct[AX_CMAX], lt[AX_CMAX];
    int rc = DS_OK;
    if (!H || !K || !gl || !J || !rhs || !xt || !glt || !Jt || !ipiv) {
        rc = DS_FAIL(err, DS_ENUMERIC, "out of memory");
        goto done;
    }
    initial_multipliers(M, gl, c, J);
    M->converged = 0;
    double mu = 0.0, fscale = 1.0;
    for (M->iterations = 0;; M->iterations++) {
        double phi = kkt_residual(M, M->x, M->lambda, gl, c, J, H, &fscale);
        M->residual = max_abs(gl, n);
        M->cons_residual = max_abs(c, m);
        M->force_scale = fscale;
        if (!isfinite(phi)) {
            rc = DS_FAIL(err, DS_ENUMERIC, "axisymmetric Newton: non-finite residual at iteration %d",
                         M->iterations);
            goto done;
        }
        if (M->residual <= AX_TOL * fscale && M->cons_residual <= AX_TOL) {
            M->converged = 1;
            break;
        }
        if (M->iterations >= AX_MAXIT)
            break;
        double hdiag = 0.0;
        for (int j = 0; j < n; j++)
            hdiag = fmax(hdiag, fabs(H[(size_t)j * n + j]));
        int accepted = 0;
        for (int tries = 0; tries < 30 && !accepted; tries++) {
            if (!bordered_solve(n, m, H, J, gl, c, mu, K, rhs, ipiv)) {
                rc = DS_FAIL(err, DS_ENUMERIC,
                             "axisymmetric Newton: singular bordered matrix at iteration %d "
                             "(residual %.3g)", M->iterations, M->residual);
                goto done;
            }
            double step = 1.0;
            for (int ls = 0; ls <= AX_LS && !accepted; ls++, step *= 0.5) {
                for (int j = 0; j < n; j++)
                    xt[j] = M->x[j] + step * rhs[j];
                for (int i = 0; i < m; i++)
                    lt[i] = M->lambda[i] + step * rhs[n + i];
                if (!admissible(M, xt))
                    continue;
                double pt = kkt_residual(M, xt, lt, glt, ct, Jt, NULL, NULL);
                if (isfinite(pt) && pt <= (1.0 - 1e-4 * step) * phi)
                    accepted = 1;
            }
            if (accepted)
                mu = mu > AX_MU0 * hdiag ? 0.1 * mu : 0.0;
            else
                mu = mu > 0.0 ? 10.0 * mu : AX_MU0 * hdiag;
        }
        if (!accepted) /* at rounding level the residual no longer falls: the state stands */
            break;
        memcpy(M->x, xt, sizeof(double) * n);
        memcpy(M->lambda, lt, sizeof(double) * m);
    }
    if (!M->converged && !(M->residual <= 1e3 * AX_TOL * fscale && M->cons_residual <= 1e3 * AX_TOL))
        rc = DS_FAIL(err, DS_ENUMERIC,
                     "axisymmetric Newton did not converge: residual %.3g (force scale %.3g), "
                     "constraints %.3g after %d iterations", M->residual, fscale,
                     M->cons_residual, M->iterations);
done:
    free(H);
    free(K);
    free(gl);
    free(J);
    free(rhs);
    free(xt);
    free(glt);
    free(Jt);
    free(ipiv);
    return rc;
}

