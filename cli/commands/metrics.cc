// forager metrics EVENTS.csv [--json] [--beacon-wandering active]: the thesis' five metrics
// (6.1-6.2) of one run's log.
#include "forager/metrics.h"

#include <cstdio>
#include <memory>
#include <string>

#include "command.h"

namespace forager::cli {
namespace {

struct MetricsArgs {
  std::string events;
  bool json = false;
  std::string beacon_wandering = "wandering";
};

Registrar reg("metrics", "Compute the thesis' five metrics (minutes) from a run's events.csv",
              [](CLI::App& sub) -> Action {
                auto a = std::make_shared<MetricsArgs>();
                sub.add_option("events", a->events, "The run's events.csv")->required();
                sub.add_flag("--json", a->json,
                             "Print the metrics as JSON (the shape of metrics.json)");
                sub.add_option("--beacon-wandering", a->beacon_wandering,
                               "Wandering round a reached beacon counts as wandering (the "
                               "thesis, default) or active (following)")
                    ->check(CLI::IsMember({"wandering", "active"}))
                    ->capture_default_str();
                return [a]() {
                  Metrics m;
                  std::string error;
                  MetricsOptions options;
                  options.beacon_wandering_is_wandering = a->beacon_wandering == "wandering";
                  if (!ParseEventsFile(a->events, &m, &error, options)) throw BadInput(error);
                  if (a->json) {
                    std::printf("%s\n", MetricsToJson(m).dump(2).c_str());
                  } else {
                    std::printf("%s", FormatMetricsTable(m).c_str());
                  }
                  return kExitOk;
                };
              });

}  // namespace
}  // namespace forager::cli
