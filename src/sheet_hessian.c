/* sheet_hessian.c -- the element matrices of the sheet's Newton matrix
 * (see include/sheet.h; used by sheet_relax.c).
 *
 *  - triangles: W = A_ref w(C), C = F^T F, with S = dw/dC and the tangent
 *    CC = d^2 w / dC dC (Voigt form, basis C11, C22, sqrt2 C12):
 *      d^2 W [dF', dF] = A_ref dC' : CC : dC + 2 A_ref tr(dF'^T dF S),
 *    the material and geometric parts.  Both are projected onto their
 *    positive semi-definite parts (S as a 2x2, CC as a 3x3 matrix), which
 *    changes nothing for stretched triangles and keeps the matrix positive
 *    semi-definite where the sheet is compressed (where the exact Hessian is
 *    indefinite and Newton would climb); with exact set they
 *    are not (sheet_relax's Levenberg-Marquardt steps shift it instead).
 *  - hinges (bending): F_b = k sum (1 - n1.n2) = (k/2) sum |n1 - n2|^2, a
 *    sum of squares, so the Gauss-Newton matrix k J^T J (J = d(n1-n2)/dx) is
 *    positive semi-definite and exact on a flat sheet. */
#include "sheet_solver.h"

#include <math.h>
#include <string.h>

#define SQRT2 1.41421356237309504880

/* ---- small dense symmetric helpers ---- */

/* Cyclic Jacobi: A (n x n, row-major, n <= 3) -> eigenvalues on the
 * diagonal, eigenvectors in the columns of V. */
static void sym_eigen(int n, double *A, double *V)
{
    for (int i = 0; i < n * n; i++)
        V[i] = (i % (n + 1)) == 0;
    for (int sweep = 0; sweep < 30; sweep++) {
        double off = 0.0, diag = 0.0;
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++)
                if (i != j)
                    off += A[n * i + j] * A[n * i + j];
                else
                    diag += A[n * i + j] * A[n * i + j];
        if (off <= 1e-32 * diag || off == 0.0)
            return;
        for (int p = 0; p < n; p++)
            for (int q = p + 1; q < n; q++) {
                double apq = A[n * p + q];
                if (apq == 0.0)
                    continue;
                double theta = (A[n * q + q] - A[n * p + p]) / (2.0 * apq);
                double t = (theta >= 0 ? 1.0 : -1.0) / (fabs(theta) + sqrt(theta * theta + 1.0));
                double c = 1.0 / sqrt(t * t + 1.0), s = t * c;
                for (int k = 0; k < n; k++) { /* A <- A R */
                    double akp = A[n * k + p], akq = A[n * k + q];
                    A[n * k + p] = c * akp - s * akq;
                    A[n * k + q] = s * akp + c * akq;
                }
                for (int k = 0; k < n; k++) { /* A <- R^T A */
                    double apk = A[n * p + k], aqk = A[n * q + k];
                    A[n * p + k] = c * apk - s * aqk;
                    A[n * q + k] = s * apk + c * aqk;
                }
                for (int k = 0; k < n; k++) {
                    double vkp = V[n * k + p], vkq = V[n * k + q];
                    V[n * k + p] = c * vkp - s * vkq;
                    V[n * k + q] = s * vkp + c * vkq;
                }
            }
    }
}

/* Positive definite by the leading minors (n <= 3)? */
static int is_positive_definite(int n, const double *A)
{
    if (A[0] <= 0.0)
        return 0;
    double m2 = A[0] * A[n + 1] - A[1] * A[n];
    if (n == 2 || m2 <= 0.0)
        return n == 2 ? m2 > 0.0 : 0;
    double det = A[0] * (A[4] * A[8] - A[5] * A[7]) - A[1] * (A[3] * A[8] - A[5] * A[6]) +
                 A[2] * (A[3] * A[7] - A[4] * A[6]);
    return det > 0.0;
}

/* A <- its positive semi-definite part (negative eigenvalues set to 0). */
static void psd_project(int n, double *A)
{
    if (is_positive_definite(n, A))
        return;
    double E[9], V[9];
    memcpy(E, A, (size_t)n * n * sizeof *A);
    sym_eigen(n, E, V);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            double sum = 0.0;
            for (int k = 0; k < n; k++)
                sum += V[n * i + k] * fmax(E[n * k + k], 0.0) * V[n * j + k];
            A[n * i + j] = sum;
        }
}

/* ---- material laws: S = dw/dC (2x2) and CC = d^2 w/dC dC (3x3 Voigt) ---- */

/* Skalak (Eq. eq.Skalak): S = (kS/6)(I1 + 1) 1 + c3 adj C, c3 = (kA I2 - kS)/6;
 * dS = (kS/6) tr(dC) 1 + (kA/6)(adj C : dC) adj C + c3 adj(dC), and
 * adj(dC) = tr(dC) 1 - dC. */
static void skalak_law(double kS, double kA, double C11, double C12, double C22, double *S,
                       double *CC)
{
    double I1 = C11 + C22 - 2.0, I2 = C11 * C22 - C12 * C12 - 1.0;
    double c3 = (kA * I2 - kS) / 6.0, ws = kS / 6.0 * (I1 + 1.0);
    S[0] = ws + c3 * C22;
    S[1] = S[2] = -c3 * C12;
    S[3] = ws + c3 * C11;
    const double a[3] = {1.0, 1.0, 0.0}, b[3] = {C22, C11, -SQRT2 * C12};
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            CC[3 * i + j] = (kS / 6.0 + c3) * a[i] * a[j] + kA / 6.0 * b[i] * b[j] - c3 * (i == j);
}

/* Constant tension: w = T J, J = sqrt(det C); S = (T J/2) C^-1,
 * dS = (T J/4)(C^-1 : dC) C^-1 - (T J/2) C^-1 dC C^-1. */
static void tension_law(double T, double C11, double C12, double C22, double *S, double *CC)
{
    double det = C11 * C22 - C12 * C12, J = sqrt(det);
    double p = C22 / det, q = -C12 / det, r = C11 / det; /* C^-1 */
    S[0] = 0.5 * T * J * p;
    S[1] = S[2] = 0.5 * T * J * q;
    S[3] = 0.5 * T * J * r;
    const double c[3] = {p, r, SQRT2 * q};
    const double Q[9] = {p * p,          q * q,          SQRT2 * p * q, /* dC -> C^-1 dC C^-1 */
                         q * q,          r * r,          SQRT2 * q * r,
                         SQRT2 * p * q,  SQRT2 * q * r,  p * r + q * q};
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            CC[3 * i + j] = 0.25 * T * J * c[i] * c[j] - 0.5 * T * J * Q[3 * i + j];
}

/* ---- element matrices ---- */

/* 9x9 Newton matrix of triangle t, corners in the order of s->m.tri. */
static void triangle_hessian(const sheet_sim *s, const double *x, int t, int exact, double *He)
{
    const int nt = s->nt;
    const double *sh = s->sk.shape;
    const double B11 = sh[t], B12 = sh[nt + t], B22 = sh[2 * nt + t], A = sh[3 * nt + t];
    /* F_alpha = sum_k x_k G[k][alpha]: F = [x1-x0, x2-x0] D_ref^-1 */
    const double G[3][2] = {{-B11, -(B12 + B22)}, {B11, B12}, {0.0, B22}};
    const int *v = s->m.tri + 3 * t;
    double F[2][3] = {{0}};
    for (int k = 0; k < 3; k++)
        for (int i = 0; i < 3; i++)
            for (int al = 0; al < 2; al++)
                F[al][i] += x[3 * v[k] + i] * G[k][al];
    double C11 = F[0][0] * F[0][0] + F[0][1] * F[0][1] + F[0][2] * F[0][2];
    double C12 = F[0][0] * F[1][0] + F[0][1] * F[1][1] + F[0][2] * F[1][2];
    double C22 = F[1][0] * F[1][0] + F[1][1] * F[1][1] + F[1][2] * F[1][2];
    double S[4], CC[9];
    if (s->model == SHEET_MODEL_TENSION)
        tension_law(s->tension, C11, C12, C22, S, CC);
    else
        skalak_law(s->kS, s->kA, C11, C12, C22, S, CC);
    if (!exact) {
        psd_project(2, S);
        psd_project(3, CC);
    }
    /* M[k][a][i] = d v(C)_a / d x_{k,i} */
    double M[3][3][3], CM[3][3][3];
    for (int k = 0; k < 3; k++)
        for (int i = 0; i < 3; i++) {
            M[k][0][i] = 2.0 * G[k][0] * F[0][i];
            M[k][1][i] = 2.0 * G[k][1] * F[1][i];
            M[k][2][i] = SQRT2 * (G[k][1] * F[0][i] + G[k][0] * F[1][i]);
        }
    for (int k = 0; k < 3; k++)
        for (int a = 0; a < 3; a++)
            for (int i = 0; i < 3; i++)
                CM[k][a][i] = CC[3 * a] * M[k][0][i] + CC[3 * a + 1] * M[k][1][i] +
                              CC[3 * a + 2] * M[k][2][i];
    for (int k = 0; k < 3; k++)
        for (int l = 0; l < 3; l++) {
            double g = 0.0;
            for (int al = 0; al < 2; al++)
                for (int be = 0; be < 2; be++)
                    g += G[k][al] * S[2 * al + be] * G[l][be];
            for (int i = 0; i < 3; i++)
                for (int j = 0; j < 3; j++) {
                    double mat = M[k][0][i] * CM[l][0][j] + M[k][1][i] * CM[l][1][j] +
                                 M[k][2][i] * CM[l][2][j];
                    He[9 * (3 * k + i) + 3 * l + j] = A * mat + (i == j ? 2.0 * A * g : 0.0);
                }
        }
}

static void skew(const double *a, double *K)
{
    K[0] = 0.0;   K[1] = -a[2]; K[2] = a[1];
    K[3] = a[2];  K[4] = 0.0;   K[5] = -a[0];
    K[6] = -a[1]; K[7] = a[0];  K[8] = 0.0;
}

/* D[p] = d n / d x_p (3x3 row-major) for the unit normal of the triangle
 * (x0, x1, x2): dn = (1 - n n^T)/|N| dN, N = (x1-x0) x (x2-x0). */
static void normal_jacobian(const double *x0, const double *x1, const double *x2, double D[3][9])
{
    double e1[3], e2[3], d21[3], N[3];
    for (int i = 0; i < 3; i++) {
        e1[i] = x1[i] - x0[i];
        e2[i] = x2[i] - x0[i];
        d21[i] = e2[i] - e1[i];
    }
    N[0] = e1[1] * e2[2] - e1[2] * e2[1];
    N[1] = e1[2] * e2[0] - e1[0] * e2[2];
    N[2] = e1[0] * e2[1] - e1[1] * e2[0];
    double len = sqrt(N[0] * N[0] + N[1] * N[1] + N[2] * N[2]);
    double n[3] = {N[0] / len, N[1] / len, N[2] / len}, P[9], K[3][9];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            P[3 * i + j] = ((i == j) - n[i] * n[j]) / len;
    skew(d21, K[0]);
    skew(e2, K[1]);
    for (int i = 0; i < 9; i++)
        K[1][i] = -K[1][i];
    skew(e1, K[2]);
    for (int p = 0; p < 3; p++)
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                D[p][3 * i + j] = P[3 * i] * K[p][j] + P[3 * i + 1] * K[p][3 + j] +
                                  P[3 * i + 2] * K[p][6 + j];
}

/* 12x12 Gauss-Newton matrix k J^T J of hinge h = {i, j, k, l}: triangles
 * (i, j, k) and (j, i, l), residual n1 - n2. */
static void hinge_hessian(const sheet_sim *s, const double *x, int h, double kh, double *He)
{
    const int *q = s->bh.hinge + 4 * h;
    double D1[3][9], D2[3][9], J[4][9];
    normal_jacobian(x + 3 * q[0], x + 3 * q[1], x + 3 * q[2], D1);
    normal_jacobian(x + 3 * q[1], x + 3 * q[0], x + 3 * q[3], D2);
    for (int i = 0; i < 9; i++) {
        J[0][i] = D1[0][i] - D2[1][i];
        J[1][i] = D1[1][i] - D2[0][i];
        J[2][i] = D1[2][i];
        J[3][i] = -D2[2][i];
    }
    for (int a = 0; a < 4; a++)
        for (int c = 0; c < 3; c++)
            for (int b = 0; b < 4; b++)
                for (int d = 0; d < 3; d++)
                    He[12 * (3 * a + c) + 3 * b + d] =
                        kh * (J[a][c] * J[b][d] + J[a][3 + c] * J[b][3 + d] +
                              J[a][6 + c] * J[b][6 + d]);
}

/* ---- assembly: every element matrix goes to a sink ---- */

void sheet_newton_elements(const sheet_sim *s, const double *x, int exact, sheet_element_sink sink,
                           void *ctx)
{
    double He[144];
    for (int t = 0; t < s->nt; t++) {
        triangle_hessian(s, x, t, exact, He);
        sink(ctx, 3, s->m.tri + 3 * t, He);
    }
    if (s->model != SHEET_MODEL_SKALAK || s->kb == 0.0)
        return;
    const double kh = BENDING_K_OVER_KB * s->kb;
    for (int h = 0; h < s->bh.nh; h++) {
        hinge_hessian(s, x, h, kh, He);
        sink(ctx, 4, s->bh.hinge + 4 * h, He);
    }
}
