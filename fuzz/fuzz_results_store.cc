// Fuzz target: the results-store reader (campaign/results_store.h, OpenReadOnly and the queries the
// report and `campaigns` commands make). The input is the database file's bytes.
// Contract checked beyond "no crash": a rejected file throws std::runtime_error naming the file, and
// reading -- accepted or rejected -- leaves the file byte-for-byte unchanged (read paths never write).
#include <unistd.h>

#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include "campaign/results_store.h"
#include "fuzz/fuzz_target.h"

namespace {

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void ReadEverything(const std::string& path) {
  tb::ResultsStore store = tb::ResultsStore::OpenReadOnly(path);
  (void)store.LatestCampaign();
  int read = 0;
  for (const tb::CampaignInfo& c : store.Campaigns()) {
    if (++read > 8) break;  // a fuzzed file may list many; a few exercise every column
    (void)store.FindCampaign(c.id);
    (void)store.CompletedTrials(c.id);
    (void)store.Trials(c.id);
    (void)store.FindFinished(c.scenario_hash, c.shard_index, c.shard_count);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using tb::fuzz::FuzzViolation;
  static const std::string path = tb::fuzz::ScratchPath("store") + ".sqlite";
  tb::fuzz::WriteScratch(path, data, size);
  try {
    ReadEverything(path);
  } catch (const std::runtime_error& e) {
    tb::fuzz::ExpectNamedError(e.what(), path);
  } catch (const std::exception& e) {
    FuzzViolation(std::string("the results-store reader threw a non-runtime_error: ") + e.what());
  }
  const std::string after = Slurp(path);
  if (after.size() != size || (size > 0 && after.compare(0, size, reinterpret_cast<const char*>(data), size) != 0)) {
    FuzzViolation("a read-only open changed the database file");
  }
  // A WAL-mode file may get -wal/-shm companions from the reader; the next input starts clean.
  unlink((path + "-wal").c_str());
  unlink((path + "-shm").c_str());
  return 0;
}
