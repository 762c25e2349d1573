// One BLAS thread per process: a campaign or sweep shard is one process per core, so a
// threaded BLAS would only oversubscribe the cores the scheduler gave out.
#pragma once

namespace obsctl::campaign {

// Sets OPENBLAS_NUM_THREADS, OMP_NUM_THREADS and MKL_NUM_THREADS to 1 for this process's
// children (the CSDP solver runs in one), and tells an OpenBLAS already loaded here.
void useOneBlasThread();

}  // namespace obsctl::campaign
