#include "campaign/shard.hpp"

#include <cstdlib>
#include <initializer_list>
#include <tuple>
#include <utility>

#include "spec/input_error.hpp"

namespace obsctl::campaign {

std::pair<long, long> shardRange(long total, long index, long count) {
  const auto at = [&](long i) { return static_cast<long>(static_cast<long long>(total) * i / count); };
  return {at(index), at(index + 1)};
}

Shard resolveShard(std::optional<long> index, std::optional<long> count, long runs) {
  Shard s;
  s.count = count.value_or(1);
  if (s.count < 1) throw InputError("command line", "--count", "must be at least 1");
  s.source = "--index";
  if (!index) {
    for (const char* name : {"SLURM_ARRAY_TASK_ID", "JOB_COMPLETION_INDEX"}) {
      const char* v = std::getenv(name);
      if (v == nullptr || *v == '\0') continue;
      char* end = nullptr;
      const long i = std::strtol(v, &end, 10);
      if (*end != '\0') throw InputError("environment", name, "'" + std::string(v) + "' is not an integer");
      index = i;
      s.source = name;
      break;
    }
  }
  if (!index) {
    index = 0;
    s.source = "default";
  }
  s.index = *index;
  if (s.index < 0 || s.index >= s.count)
    throw InputError(s.source == "--index" ? "command line" : "environment", s.source,
                     std::to_string(s.index) + " is not a shard of --count " + std::to_string(s.count) + " (0.." +
                         std::to_string(s.count - 1) + ")");
  if (s.count > runs)
    throw InputError("command line", "--count", std::to_string(s.count) + " shards for " + std::to_string(runs) + " items: some would have nothing to do");
  std::tie(s.begin, s.end) = shardRange(runs, s.index, s.count);
  return s;
}

}  // namespace obsctl::campaign
