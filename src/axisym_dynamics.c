/* axisym_dynamics.c -- the axisymmetric scenes: the free drop's decay rate
 * and the contact-angle relaxation on the plane (include/axisym_dynamics.h). */
#include "axisym_dynamics.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "freedrop.h"
#include "output.h"

static double legendre(int l, double c)
{
    double p0 = 1, p1 = c;
    if (l == 0)
        return p0;
    for (int k = 2; k <= l; k++) {
        double p2 = ((2 * k - 1) * c * p1 - (k - 1) * p0) / k;
        p0 = p1, p1 = p2;
    }
    return p1;
}

double ax_drop_amplitude(const ax_drop *d, const double *x, int l)
{
    int nn = d->nn;
    double *A = malloc(sizeof(double) * 4 * (size_t)nn), *y = A + 3 * nn;
    if (!A)
        return NAN;
    for (int i = 0; i < nn; i++) {
        double R = hypot(x[2 * i], x[2 * i + 1]), c = x[2 * i + 1] / R;
        A[3 * i] = 1, A[3 * i + 1] = c, A[3 * i + 2] = legendre(l, c);
        y[i] = R;
    }
    double a = NAN;
    if (LAPACKE_dgels(LAPACK_ROW_MAJOR, 'N', nn, 3, 1, A, 3, y, 1) == 0)
        a = y[2] / y[0];
    free(A);
    return a;
}

/* d(amplitude)/dt along the velocity field du at x (central difference) */
static double amplitude_rate(const ax_drop *d, const double *x, const double *du, int l, double *w)
{
    double un = 0;
    for (int k = 0; k < d->n2; k++)
        un = fmax(un, fabs(du[k]));
    double eps = 1e-6 / (un > 0 ? un : 1);
    for (int k = 0; k < d->n2; k++)
        w[k] = x[k] + eps * du[k];
    double ap = ax_drop_amplitude(d, w, l);
    for (int k = 0; k < d->n2; k++)
        w[k] = x[k] - eps * du[k];
    return (ap - ax_drop_amplitude(d, w, l)) / (2 * eps);
}

int ax_freedrop_linear_rate(const ds_params *p, int n, int l, double A, double *rate, ds_err *err)
{
    ax_drop d[3];
    double amp[3] = {0}, adot[3] = {0};
    int rc = DS_OK, made = 0;
    double sgn[3] = {0, 1, -1};
    for (int m = 0; m < 3 && rc == DS_OK; m++) {
        rc = ax_drop_init_free(&d[m], p, n, l, sgn[m] * A, err);
        made = m + 1; /* the init clears d[m] first: freeing it is safe even on failure */
        if (rc == DS_OK)
            rc = ax_drop_velocity(&d[m], NULL, err);
    }
    double *w = rc == DS_OK ? malloc(sizeof(double) * 2 * (size_t)d[0].n2) : NULL;
    if (rc == DS_OK && !w)
        rc = DS_FAIL(err, DS_ENUMERIC, "out of memory");
    if (rc == DS_OK) {
        double *du = w + d[0].n2;
        for (int m = 1; m < 3; m++) { /* the perturbed drop's velocity less the sphere's */
            for (int k = 0; k < d[0].n2; k++)
                du[k] = d[m].u[k] - d[0].u[k];
            amp[m] = ax_drop_amplitude(&d[m], d[m].x, l);
            adot[m] = amplitude_rate(&d[m], d[m].x, du, l, w);
        }
        *rate = -(adot[1] - adot[2]) / (amp[1] - amp[2]);
    }
    free(w);
    for (int m = 0; m < made; m++)
        ax_drop_free(&d[m]);
    return rc;
}

/* relax_rate as the 3D code fits it (src/scene.c): the exponential rate of
 * |observable - final| over the samples between 3 % and 30 % of its largest
 * deviation */
static double fit_relaxation_series(int n, const double *t, const double *obs)
{
    if (n < 5)
        return NAN;
    double fin = obs[n - 1], dmax = 0;
    for (int k = 0; k < n; k++)
        dmax = fmax(dmax, fabs(obs[k] - fin));
    double *tt = malloc(sizeof(double) * 2 * (size_t)n), *aa = tt ? tt + n : NULL;
    int m = 0;
    for (int k = 0; tt && k < n; k++) {
        double dv = fabs(obs[k] - fin);
        if (dv < 0.3 * dmax && dv > 0.03 * dmax)
            tt[m] = t[k], aa[m++] = dv;
    }
    double r = m >= 3 ? fit_exponential_rate(m, tt, aa, NULL) : NAN;
    free(tt);
    return r;
}

static const char *ax_series_cols[] = {"t", "energy", "volume", "max_speed", "pressure",
                                       "dt", "observable", "line_radius"};

int axisym_dynamics_run(const ds_params *p, int scene, int n, const char *out_dir,
                        ax_run_result *res, ds_err *err)
{
    memset(res, 0, sizeof *res);
    if (n <= 0)
        n = scene == AX_SCENE_RIGID ? 16 : 32;
    ax_drop d;
    int l = p->mode_l >= 2 ? p->mode_l : 2;
    if (scene == AX_SCENE_FREE_DROP)
        DS_TRY(ax_drop_init_free(&d, p, n, l, p->amplitude, err));
    else if (scene == AX_SCENE_RIGID)
        DS_TRY(ax_drop_init_rigid(&d, p, n, (n + 1) / 2, p->theta_eq_deg, err));
    else
        return DS_FAIL(err, DS_EINPUT, "axisymmetric scene %d unknown", scene);
    double dt = p->dt > 0 ? p->dt : ax_drop_auto_dt(&d);
    double theory = freedrop_rate_theory(l, p->eta, 1.0);
    double t_end = p->t_end > 0 && p->t_end < T_END_CAP ? p->t_end
                   : scene == AX_SCENE_FREE_DROP ? 3.0 / theory : 1.0;
    int nmax = (int)ceil(t_end / dt) + 1, rc = DS_OK;
    double *t = malloc(sizeof(double) * 2 * (size_t)(nmax + 1)), *obs = t ? t + nmax + 1 : NULL;
    csv_table *tab = csv_table_new(8, ax_series_cols);
    if (!t || !tab) {
        free(t), csv_table_free(tab), ax_drop_free(&d);
        return DS_FAIL(err, DS_ENUMERIC, "out of memory");
    }
    int k = 0;
    double time = 0;
    for (; rc == DS_OK; k++) {
        rc = ax_drop_velocity(&d, NULL, err);
        if (rc != DS_OK)
            break;
        double vmax = 0;
        for (int c = 0; c < d.n2; c++)
            vmax = fmax(vmax, fabs(d.u[c]));
        t[k] = time;
        obs[k] = scene == AX_SCENE_FREE_DROP ? ax_drop_amplitude(&d, d.x, l)
                                             : ax_drop_contact_angle(&d, d.x) * 180 / M_PI;
        double row[8] = {time, ax_drop_energy(&d, d.x), ax_drop_volume(&d, d.x), vmax, d.pressure,
                         dt, obs[k], d.cl >= 0 ? d.x[2 * d.cl] : NAN};
        rc = csv_table_add_row(tab, row, err);
        if (rc != DS_OK || k >= nmax - 1)
            break;
        rc = ax_drop_step(&d, dt, err);
        time += dt;
    }
    if (rc == DS_OK && out_dir)
        rc = csv_table_write(tab, out_dir, "series.csv", err);
    if (rc == DS_OK) {
        int nk = k + 1;
        if (scene == AX_SCENE_FREE_DROP) { /* slope of log a over 0.3 .. 2.5 e-folds */
            int m = 0;
            for (int j = 0; j < nk; j++)
                if (t[j] * theory >= 0.3 && t[j] * theory <= 2.5)
                    t[m] = t[j], obs[m++] = obs[j];
            res->rate = m >= 3 ? fit_exponential_rate(m, t, obs, NULL) : NAN;
            res->rate_theory = theory;
        } else {
            res->rate = fit_relaxation_series(nk, t, obs);
            res->rate_theory = NAN;
        }
        res->steps = k;
        res->t_final = time;
        res->energy = ax_drop_energy(&d, d.x);
        res->volume_rel_error = ax_drop_volume(&d, d.x) / d.V0 - 1;
        res->theta_deg = d.cl >= 0 ? ax_drop_contact_angle(&d, d.x) * 180 / M_PI : NAN;
        res->contact_radius = d.cl >= 0 ? d.x[2 * d.cl] : NAN;
    }
    free(t);
    csv_table_free(tab);
    ax_drop_free(&d);
    return rc;
}
