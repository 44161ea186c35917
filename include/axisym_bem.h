/* axisym_bem.h -- the axisymmetric droplet's boundary-integral operators on a
 * meridian of cubic-spline elements (docs/axisym_bem.md).
 *
 * The meridian is one or two pieces of uniformly parametrised cubic splines
 * through the nodes: a free drop is one piece from the north pole to the
 * south pole; a drop on a plane is the cap (apex -> contact line) and the
 * wetted base (contact line -> axis), sharing the contact-line node.  An end
 * on the axis closes the spline by mirror symmetry (r odd, z even); a free
 * end (the contact line) is not-a-knot.  With the parametrisation fixed the
 * curve is linear in the nodes, x(t) = sum_j x_j phi_j(t), so the energy's
 * exact gradient is a Galerkin integral and the traction lives in the same
 * basis (nodal values).
 *
 * Node vector x: x[2i] = r_i, x[2i+1] = z_i (outward orientation: the fluid
 * lies to the right of the direction of increasing node index).  Operator
 * rows and columns are (2i + a), a = 0 (r), 1 (z); row-major, 2nn x 2nn.
 *
 *   X   single layer, u = X f: X[(i,a),(j,b)] = (1/8 pi eta) int M_ab(x_i, x)
 *       phi_j^b(x) dl, f in the nodal basis (force per area);
 *   CY  jump + double layer, (c + Y) u, Y[(i,a),(j,b)] = (1/8 pi) int
 *       Q_ab(x_i, x) phi_j^b dl and c_i from the rigid-translation identity
 *       (u = e_z and u = e_x), so that CY u = X f is the interior
 *       boundary-integral equation (SPEC section 4) at every node, corner or
 *       not.  On an axis node the r row is the identity (u_r = 0).
 */
#ifndef DS_AXISYM_BEM_H
#define DS_AXISYM_BEM_H

#include "common.h"

enum { AX_END_AXIS = 0, AX_END_FREE = 1 };

/* Quadrature: AX_GAUSS points per element; on the two elements next to a
 * collocation node AX_GRADE_LEVELS geometric levels (ratio AX_GRADE_RATIO)
 * toward the node, AX_GRADE_POINTS points on the outermost, one fewer on
 * each next one (at least AX_GRADE_MIN).  Chosen by the study in
 * docs/axisym_bem.md (operator entries to ~1e-13 of the largest). */
#define AX_GAUSS 10
#define AX_GRADE_LEVELS 6
#define AX_GRADE_RATIO 0.15
#define AX_GRADE_POINTS 12
#define AX_GRADE_MIN 4
#define AX_GRADE_MAX 32        /* most points ax_bem_set_grading accepts */
#define AX_GRADE_MAX_LEVELS 14 /* 0.15^14 = 3e-12: deeper, the kernels' k'^4 underflow */

typedef struct ax_bem {
    int nn, nel, npiece;
    int piece_first[2], piece_ne[2], piece_end[2][2];
    int *el_node0;          /* element e spans nodes el_node0[e], el_node0[e] + 1 */
    int *el_piece;
    double *cr, *cz;        /* nel x 4 x nn: cubic coefficients (tau^0..3) of r and z */
    int nq;                 /* regular points: AX_GAUSS per element */
    double *qt, *qw;        /* their tau and weight */
    double *Sr, *Sz;        /* nq x nn: basis values of the r and z splines */
    double *Tr, *Tz;        /* nq x nn: basis derivatives d/dtau */
    int ngr;                /* graded rule on [0,1], singular at 0: (levels + 1) x points */
    double *grx, *grw;
    double eta;
    int subtract;           /* single-layer log subtraction on self elements (default 1) */
} ax_bem;

/* A meridian of npiece pieces with ne[p] elements and end types ends[p][0..1]
 * (piece p + 1 starts at the last node of piece p). */
int ax_bem_init(ax_bem *b, int npiece, const int *ne, const int (*ends)[2], double eta,
                ds_err *err);
void ax_bem_free(ax_bem *b);

/* Replace the graded rule by one of `levels` levels of `points` points
 * (1..AX_GRADE_MAX each; for convergence studies). */
int ax_bem_set_grading(ax_bem *b, int levels, int points, ds_err *err);

/* Geometry at the regular points: r, z, r', z', J = |x'|, outward normal. */
typedef struct ax_points {
    double *r, *z, *rp, *zp, *J, *nr, *nz;
} ax_points;
int ax_points_alloc(const ax_bem *b, ax_points *p);
void ax_points_free(ax_points *p);
void ax_points_eval(const ax_bem *b, const double *x, ax_points *p);

/* The operators X and CY (see above) at the nodes x. */
int ax_bem_assemble(const ax_bem *b, const double *x, double *X, double *CY, ds_err *err);

/* Mass matrix int phi_i^a phi_j^a dA over the elements [e0, e1) (2nn x 2nn,
 * block diagonal in the component; a zero row of an axis node's r is left
 * zero: the caller regularises). */
void ax_bem_mass(const ax_bem *b, const double *x, int e0, int e1, double *Mass);

/* Area 2 pi int r dl over elements [e0, e1) and its gradient (added to
 * grad, 2nn, if non-NULL, times scale). */
double ax_bem_area(const ax_bem *b, const double *x, int e0, int e1, double scale, double *grad);

/* Enclosed volume -pi int r^2 z' dtau (whole meridian) and its gradient
 * (written to grad if non-NULL). */
double ax_bem_volume(const ax_bem *b, const double *x, double *grad);

/* Position and tangent d/dtau of element e at tau (nodes x). */
void ax_bem_element_point(const ax_bem *b, const double *x, int e, double tau, double pos[2],
                          double tan[2]);

/* The cubic coefficients of every element for the nodes x:
 * k[(2 e + comp) * 4 + m] multiplies tau^m (comp 0 = r, 1 = z); 8 nel values. */
void ax_bem_element_coeffs(const ax_bem *b, const double *x, double *k);

#endif
