/* blocking.h -- the one table of block sizes used by the tuned kernels.
 * Change them here only; bench/ measures their effect. */
#ifndef DS_BLOCKING_H
#define DS_BLOCKING_H

/* Stokes assembly: targets per block (rows of X and Y kept hot in L1/L2). */
#define STOKES_TARGET_BLOCK 16
/* Stokes assembly: panels (triangles) per block of the source loop. */
#define STOKES_PANEL_BLOCK 256

#endif
