// One BLAS thread in each solver child.
#pragma once

namespace obsctl::solver {

// Called in a solver child before it solves: the sweep runs several children at once on
// a machine with few cores, and extra BLAS threads slowed CSDP's many small blocks. Sets
// OPENBLAS_NUM_THREADS, OMP_NUM_THREADS and GOTO_NUM_THREADS to 1 for anything that reads
// them late, and calls OpenBLAS's openblas_set_num_threads(1) (a BLAS loaded before the
// fork has read its environment already).
void limitBlasThreads();

}  // namespace obsctl::solver
