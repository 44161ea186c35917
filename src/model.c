/* model.c -- the choice between the 3D and the axisymmetric model
 * (include/model.h; docs/axisym.md, "Which model runs").
 *
 * The axisymmetric model built so far answers equilibria: the rigid plane,
 * the tension sheet (whose flat outer sheet makes the lens independent of
 * the sheet's outline, so the square of SPEC and any disc give the same
 * answer) and the Skalak disc, clamped or stretched isotropically.  It has
 * no dynamics yet (the axisymmetric BEM is another branch's), so a question
 * with --t-end, the free drop's decay, checkpoints and bench's step times
 * stay 3D.  A square Skalak sheet is not replaced by a disc (issue 21, 5). */
#include "model.h"

#include <stdio.h>
#include <string.h>

/* Why the axisymmetric model cannot answer p, or NULL if it can. */
static const char *obstacle(const ds_params *p)
{
    if (p->protocol == PROTO_UNIAXIAL)
        return "uniaxial stretch is not axisymmetric";
    if (p->protocol == PROTO_FREE_DROP)
        return "the free drop's decay is dynamics, which needs the axisymmetric boundary "
               "integrals (not built yet)";
    if ((p->protocol == PROTO_CLAMPED || p->protocol == PROTO_ISOTROPIC) && !p->sheet_disc)
        return "the square sheet is not axisymmetric (--sheet-shape disc asks for a disc)";
    if (p->drop_mesh_given || p->sheet_mesh_given)
        return "a mesh file (--drop-mesh, --sheet-mesh) is a 3D scene";
    if (p->t_end_given)
        return "--t-end asks about the dynamics; the axisymmetric model answers equilibria only "
               "(its boundary integrals are not built yet)";
    if (p->resume || p->checkpoint_every > 0)
        return "checkpoints and --resume belong to the 3D dynamics";
    return NULL;
}

static const char *scene_name(const ds_params *p)
{
    switch (p->protocol) {
    case PROTO_RIGID:
        return "rigid plane";
    case PROTO_TENSION:
        return "tension sheet (the lens does not depend on the sheet's outline)";
    case PROTO_CLAMPED:
        return "disc sheet clamped at its rim";
    default:
        return "disc sheet stretched isotropically at its rim";
    }
}

int model_choose(const ds_params *p, model_choice *mc, ds_err *err)
{
    memset(mc, 0, sizeof *mc);
    const char *why = obstacle(p);
    if (p->model == MODEL_3D) {
        snprintf(mc->reason, sizeof mc->reason, "--model 3d");
        return DS_OK;
    }
    if (p->model == MODEL_AXISYM) {
        if (why)
            return DS_FAIL(err, DS_EINPUT, "--model axisym: %s", why);
        mc->axisym = 1;
        snprintf(mc->reason, sizeof mc->reason, "--model axisym: %s, equilibrium", scene_name(p));
        return DS_OK;
    }
    if (!why && p->command == CMD_BENCH)
        why = "bench times the steps of the 3D dynamics";
    if (why) {
        snprintf(mc->reason, sizeof mc->reason, "auto: 3d, %s", why);
        return DS_OK;
    }
    mc->axisym = 1;
    snprintf(mc->reason, sizeof mc->reason, "auto: axisymmetric %s, equilibrium", scene_name(p));
    return DS_OK;
}
