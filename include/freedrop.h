/* freedrop.h -- the free-drop validation (SPEC section 5, protocol
 * free-drop): a drop in vacuum perturbed by an axisymmetric spherical
 * harmonic of degree l relaxes under surface tension at the Stokes-limit
 * rate s_l = (gamma/(eta a)) l(l+2)(2l+1) / (2(2l^2+4l+3)). */
#ifndef DS_FREEDROP_H
#define DS_FREEDROP_H

#include "mesh.h"

/* Legendre polynomial P_l(x). */
double legendre_p(int l, double x);

/* Theoretical decay rate of mode l for viscosity eta, radius a, gamma = 1. */
double freedrop_rate_theory(int l, double eta, double a);

/* Map the vertices radially onto r = a (1 + A P_l(cos theta)) about the
 * origin, then rescale about the centroid to the volume 4 pi a^3/3. */
void freedrop_perturb(const mesh *m, double *x, int l, double A, double a);

/* Amplitude a of P_l in r = r0 (1 + a P_l(cos theta)) + b.n about the vertex
 * centroid, by least squares over the vertices. */
double freedrop_amplitude(const mesh *m, const double *x, int l);

/* Least-squares slope of log|a| against t: returns the decay rate (-slope)
 * and the rms misfit of the log in *rms. */
double fit_exponential_rate(int n, const double *t, const double *a, double *rms);

#endif
