// forager-bupimo: runs the forager controller library on a real Bupimo (or on a recording of
// one). One process in place of the thesis' seven ROS nodes; see bridge/README.md.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "forager/atomic_file.h"
#include "forager/bridge/bridge_config.h"
#include "forager/bridge/bupimo_io.h"
#include "forager/bridge/bupimo_loop.h"
#include "forager/bridge/emergency_stop.h"
#include "forager/controller_loader.h"

namespace {

using forager::bridge::BridgeConfig;

int Fail(const std::string& message) {
  std::fprintf(stderr, "forager-bupimo: %s\n", message.c_str());
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "forager-bupimo: the forager controller on a Bupimo (Zumo 32U4 + Pi camera + "
      "gripper servo + Pixy), or on a recording of one"};
  std::string config_path, replay_dir, record_dir, out_dir = "bupimo-run";
  std::string controller_path, params_path, calibration_path, zumo_device, robot;
  int64_t seed = -1;
  bool fast = false, drive_zumo = false;
  app.add_option("--config", config_path, "Bridge config (JSON); built-in defaults without it")
      ->check(CLI::ExistingFile);
  app.add_option("--replay", replay_dir,
                 "Run offline on a recording (DIR/readings.jsonl + DIR/frames/*.png)");
  app.add_option("--record", record_dir, "Record frames and readings into DIR while running");
  app.add_option("--out", out_dir, "Output directory: events.csv, commands.csv, run.json")
      ->capture_default_str();
  app.add_option("--controller", controller_path, "Controller library (overrides the config)");
  app.add_option("--params", params_path, "Controller parameter file (overrides the config)");
  app.add_option("--calibration", calibration_path, "Doughnut calibration (overrides the config)");
  app.add_option("--zumo", zumo_device, "Zumo serial device (overrides zumo.device)");
  app.add_option("--robot", robot, "Robot name in events.csv (overrides the config)");
  app.add_option("--seed", seed, "Controller seed (overrides the config)")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--fast", fast, "Replay as fast as possible instead of at rate_hz");
  app.add_flag("--drive-zumo", drive_zumo, "Replay: also send the commands to the Zumo");
  // Command-line errors are bad input like a bad config: one message, exit 2 (CLI11's own
  // codes, 105 to 109, would read as failures). --help prints and exits 0.
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return Fail(std::string(e.what()) + " (--help lists the options)");
  }
  if (app.count("--robot") > 0 && !forager::bridge::ValidRobotName(robot)) {
    return Fail("--robot: " + std::string(forager::bridge::kRobotNameRule) + ", got \"" + robot +
                "\"");
  }

  // Configuration: file, then command-line overrides.
  BridgeConfig config;
  std::string error;
  if (!config_path.empty() && !forager::bridge::LoadBridgeConfig(config_path, &config, &error)) {
    return Fail(error);
  }
  if (!controller_path.empty()) config.controller = controller_path;
  if (!params_path.empty()) config.params = params_path;
  if (!calibration_path.empty()) config.calibration = calibration_path;
  if (!zumo_device.empty()) config.zumo.device = zumo_device;
  if (app.count("--robot") > 0) config.robot = robot;
  if (seed >= 0) config.seed = static_cast<uint64_t>(seed);
  if (!replay_dir.empty()) config.io = "replay";
  if (fast) config.replay.realtime = false;
  if (drive_zumo) config.replay.drive_zumo = true;
  if (config.io == "replay" && replay_dir.empty()) {
    return Fail("io is \"replay\" but no --replay DIR was given");
  }
  if (config.controller.empty()) config.controller = forager::ControllerLibrary::DefaultPath();

  // The controller, through the ABI loader only.
  std::string params_text;
  if (!forager::bridge::BuildControllerParams(config, &params_text, &error)) return Fail(error);
  auto library = forager::ControllerLibrary::Open(config.controller, &error);
  if (library == nullptr) return Fail(error);
  auto controller = library->Create(params_text, config.seed, &error);
  if (controller == nullptr) return Fail("controller parameters: " + error);

  // Stop the wheels first on SIGINT / SIGTERM, from here on.
  forager::bridge::InstallStopSignalHandlers();

  // The robot I/O, chosen by configuration.
  std::unique_ptr<forager::bridge::BupimoIo> io;
  if (config.io == "replay") {
    io = std::make_unique<forager::bridge::ReplayRobotIo>(
        replay_dir, config.replay.drive_zumo ? &config.zumo : nullptr, config.max_speed_mps);
  } else {
    io = std::make_unique<forager::bridge::HardwareRobotIo>(config);
  }
  if (!io->Start(&error)) return Fail(error);

  forager::bridge::RunLog log;
  if (!log.Open(out_dir, &error)) return Fail(error);
  {
    const nlohmann::json run = {{"program", "forager-bupimo"},
                                {"config", config.path},
                                {"io", config.io},
                                {"replay", replay_dir},
                                {"robot", config.robot},
                                {"seed", config.seed},
                                {"rate_hz", config.rate_hz},
                                {"max_speed_mps", config.max_speed_mps},
                                {"controller", library->path()},
                                {"controller_name", library->name()},
                                {"params", nlohmann::json::parse(params_text)}};
    if (!forager::WriteFileAtomic(out_dir + "/run.json", run.dump(2) + "\n", &error)) {
      return Fail(error);
    }
  }
  std::unique_ptr<forager::bridge::Recorder> recorder;
  if (!record_dir.empty()) {
    recorder = std::make_unique<forager::bridge::Recorder>();
    if (!recorder->Open(record_dir, config.rate_hz, config.robot, &error)) return Fail(error);
  }

  forager::bridge::LoopOptions options;
  options.robot = config.robot;
  options.rate_hz = config.rate_hz;
  options.max_speed_mps = config.max_speed_mps;
  options.realtime = config.io == "hardware" || config.replay.realtime;
  forager::bridge::BupimoLoop loop(io.get(), library.get(), controller.get(), options, &log,
                                   recorder.get());
  const int rc = loop.Run(forager::bridge::StopRequested());
  if (!loop.failure().empty()) {
    std::fprintf(stderr, "forager-bupimo: %s; wheels stopped, run ended\n", loop.failure().c_str());
  }
  std::fprintf(
      stderr, "forager-bupimo: %llu ticks, stopped%s\n",
      static_cast<unsigned long long>(loop.ticks()),
      forager::bridge::StopRequested().load() ? " on request" : " at the end of the replay");
  return rc;
}
