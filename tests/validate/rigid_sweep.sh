#!/bin/sh
# make validate: the rigid-plane equilibria of tests/rigid_equilibria.sh for
# every theta_eq = 30, 45, ..., 150 deg on the fine droplet (make test runs
# the same sweep on the coarse one).
RIGID_MESH=fine RIGID_ANGLES="30 45 60 75 90 105 120 135 150" exec sh tests/rigid_equilibria.sh
