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

/* Dense LU (kernels/dense_lu.c): panel width, i.e. the inner dimension of
 * the trailing update's GEMMs (OpenBLAS's single-thread DGEMM is at full
 * rate from k ~ 128 on); DENSE_LU_COLS columns per task of the trailing
 * update (a GEMM of (m x NB) x (NB x COLS): the packed L block is reused over
 * COLS columns); the recursive panel factorisation stops at DENSE_LU_LEAF
 * columns, factored by a vectorised unblocked kernel (leaf in L2). */
#define DENSE_LU_NB 192
#define DENSE_LU_COLS 384
#define DENSE_LU_LEAF 8

#endif
