/* blocking.h -- the one table of block sizes used by the tuned kernels.
 * Change them here only; bench/ measures their effect. */
#ifndef DS_BLOCKING_H
#define DS_BLOCKING_H

/* Stokes assembly: targets per block.  The far pass is vectorised across
 * them (16 = two AVX-512 or four AVX2 vectors of doubles); a thread owns the
 * block's 3 x 16 rows of X and Y. */
#define STOKES_TARGET_BLOCK 16
/* Stokes assembly: dual cells per chunk of the far pass.  A chunk's part of
 * the block's rows is staged in a buffer of 2 * 9 * TARGET_BLOCK * CELL_BLOCK
 * doubles (37 KB, L1) and then copied out row by row: storing each 3x3 block
 * straight into 96 rows 29 KB apart was TLB-bound. */
#define STOKES_CELL_BLOCK 16

/* Dense LU (kernels/dense_lu.c).  DENSE_LU_NB: panel width = the inner
 * dimension k of the trailing update's GEMMs (OpenBLAS's one-thread DGEMM:
 * 68 GFLOP/s at k = 128, 72 at k = 256 on m = 4092); DENSE_LU_COLS: most
 * columns per task of the trailing update, a GEMM (m x NB)(NB x COLS); the
 * tasks shrink towards the end of each step (guided, down to NB) for the
 * balance of the threads.  Each task packs L21 again: 9 % of the time at 256
 * columns (perf, n = 4092), ~2 % at 1024.  The recursive panel stops at DENSE_LU_LEAF columns, factored
 * by a vectorised unblocked kernel. */
#define DENSE_LU_NB 256
#define DENSE_LU_COLS 1024
/* single precision (the mixed solve's factors) */
#define DENSE_LU_NB_S 256
#define DENSE_LU_COLS_S 1024
#define DENSE_LU_LEAF 8
/* Below this order the tuned LU runs on the calling thread only: waking a
 * second thread for a few short tasks does not pay (docs/kernels.md). */
#define DENSE_LU_MIN_PAR 256

/* Sheet kernels (kernels/sheet_elastic.c): a triangle loop opens a parallel
 * region only from this many triangles.  Below it a pass is ~0.1 ms (coarse
 * sheets: 4-6 k triangles) and a Newton iteration calls several: their
 * barriers and libgomp's ~3 ms of spinning after each region cost more than
 * the second core gives wherever it is shared (coarse clamped step at 2
 * threads on the loaded 2-vCPU host: sheet 0.59-0.79 s -> 0.20-0.22 s per
 * step, docs/kernels.md "The schedule").  The fine sheet (~45 k) stays parallel. */
#define SHEET_PAR_MIN_TRIS 20000
/* The update multiplies by L11^-1 (a GEMM) instead of solving with L11 (a
 * TRSM) while max |L11^-1| stays below this; the residual of U12 then grows
 * at most by |L11^-1||L11| <= NB * DENSE_LU_INV_GROWTH over the TRSM's. */
#define DENSE_LU_INV_GROWTH 64.0

#endif
