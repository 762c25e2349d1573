// Which runs this process does: shard index of count, the runs split into count
// contiguous blocks. The index comes from --index, else SLURM_ARRAY_TASK_ID (a Slurm array
// job, indices 0..count-1), else JOB_COMPLETION_INDEX (a Kubernetes indexed Job); the
// count from --count. A shard's runs depend on (runs, index, count) alone.
#pragma once

#include <optional>
#include <string>

namespace obsctl::campaign {

struct Shard {
  long index = 0, count = 1;
  long begin = 0, end = 0;  // runs [begin, end)
  std::string source;       // where the index came from, for the log
};

// Throws InputError (field --index or --count, or the environment variable) for an index
// outside 0..count-1 or a count outside 1..runs.
Shard resolveShard(std::optional<long> index, std::optional<long> count, long runs);

// Shard index's block of items 0..total-1: [total index / count, total (index+1) / count).
std::pair<long, long> shardRange(long total, long index, long count);

}  // namespace obsctl::campaign
