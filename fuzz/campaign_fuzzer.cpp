// libFuzzer harness: campaign files (load_campaign_file). The input is written as campaign.yaml in
// a private directory that also holds the repository's scenario files, so `scenario: NAME.yaml`
// references resolve as in scenarios/. Only ConfigError may escape.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "campaign/campaign.hpp"
#include "fuzz_support.hpp"

namespace {
std::string g_campaign;
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("vtolkit-campaign-fuzz-" + std::to_string(getpid()));
  fs::create_directories(dir);
  for (const char* sub : {"scenarios/thesis", "scenarios/chapter5", "scenarios/aero"})
    for (const auto& e : fs::directory_iterator(fs::path(VTOLKIT_SOURCE_DIR) / sub))
      if (e.path().extension() == ".yaml") fs::copy_file(e.path(), dir / e.path().filename(), fs::copy_options::overwrite_existing);
  g_campaign = (dir / "campaign.yaml").string();
  static const fs::path cleanup = dir;
  std::atexit([] {
    std::error_code ec;
    std::filesystem::remove_all(cleanup, ec);
  });
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  {
    std::ofstream out(g_campaign, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  vtolkit::fuzz::expect_only_config_errors("campaign_fuzzer", [&] {
    const vtolkit::app::CampaignSpec c = vtolkit::app::load_campaign_file(g_campaign);
    if (c.runs == 0 || c.controllers.empty()) {
      std::fprintf(stderr, "campaign_fuzzer: a campaign without runs or controllers was accepted\n");
      std::abort();
    }
  });
  return 0;
}
