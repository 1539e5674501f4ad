// libFuzzer target: the events.csv reader (forager::ParseEventsCsv, RFC 4180 records through
// forager::CsvReader), the metrics computed from what it accepts, and their JSON form, as
// `forager metrics` and `forager run` use them.
//
// Checked: what it accepts, written back the way the writers write events.csv (CsvCell, %.17g
// times), reads back to the same rows; the metrics' JSON form can be written out.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "forager/csv.h"
#include "forager/metrics.h"

namespace {

using namespace forager;

void Check(bool ok) {
  if (!ok) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<EventRow> rows;
  std::string error;
  if (!ParseEventsCsv(text, "events.csv", &rows, &error)) {
    Check(!error.empty());
    return 0;
  }
  std::string again = "time_s,robot,event,detail\n";
  for (const EventRow& r : rows) {
    char time[40];
    std::snprintf(time, sizeof(time), "%.17g", r.time_s);
    again += std::string(time) + "," + CsvCell(r.robot) + "," + EventName(r.event) + "," +
             CsvCell(r.detail) + "\n";
  }
  std::vector<EventRow> back;
  Check(ParseEventsCsv(again, "again.csv", &back, &error));
  Check(back.size() == rows.size());
  for (size_t i = 0; i < rows.size(); ++i) {
    Check(back[i].time_s == rows[i].time_s && back[i].robot == rows[i].robot &&
          back[i].event == rows[i].event && back[i].detail == rows[i].detail);
  }
  RunMetrics m;
  if (ComputeMetrics(rows, "events.csv", &m, &error)) {
    const std::string json = MetricsToJson(m).dump(2);
    Check(!json.empty());
  }
  return 0;
}
