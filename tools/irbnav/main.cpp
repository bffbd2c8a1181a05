// irbnav: the command line of the navigation core. Exit codes: 0 success, 1 a check failed,
// 2 bad usage (CLI11's parse errors, with the option and what was expected).
#include <cstdio>
#include <vector>

#include <CLI/CLI.hpp>

#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "irbnav: inertial navigation between late image-recognition fixes (Dabove, Ghinamo, Lingua 2015).\n"
      "Frames: ENU navigation, body = sensor axes, q_nb body->ENU (Hamilton, w first). Times: seconds at\n"
      "the I/O edges, int64 microseconds inside. See docs/ for conventions and formats.",
      "irbnav"};
  app.set_version_flag("--version", std::string("irbnav ") + IRBNAV_VERSION);
  app.require_subcommand(1);

  irbnav::tools::CommandAction selfcheck = irbnav::tools::addSelfcheckCommand(app);
  irbnav::tools::CommandAction decode = irbnav::tools::addDecodeCommand(app);
  irbnav::tools::CommandAction devices = irbnav::tools::addDevicesCommand(app);
  irbnav::tools::CommandAction info = irbnav::tools::addInfoCommand(app);
  irbnav::tools::CommandAction capture = irbnav::tools::addCaptureCommand(app);
  irbnav::tools::CommandAction emulate = irbnav::tools::addEmulateCommand(app);
  irbnav::tools::CommandAction phone = irbnav::tools::addPhoneCommand(app);
  irbnav::tools::CommandAction replay = irbnav::tools::addReplayCommand(app);
  irbnav::tools::CommandAction fixes = irbnav::tools::addFixesCommand(app);
  irbnav::tools::CommandAction eval = irbnav::tools::addEvalCommand(app);
  irbnav::tools::CommandAction sim = irbnav::tools::addSimCommand(app);
  irbnav::tools::CommandAction table = irbnav::tools::addTableCommand(app);
  irbnav::tools::CommandAction demo = irbnav::tools::addDemoCommand(app);
  irbnav::tools::CommandAction import_tyrex = irbnav::tools::addImportTyrexCommand(app);
  irbnav::tools::CommandAction denoise = irbnav::tools::addDenoiseCommand(app);
  irbnav::tools::CommandAction noise = irbnav::tools::addNoiseCommand(app);
  irbnav::tools::CommandAction stream_lags = irbnav::tools::addStreamLagsCommand(app);
  irbnav::tools::CommandAction run = irbnav::tools::addRunCommand(app);
  irbnav::tools::CommandAction send_fix = irbnav::tools::addSendFixCommand(app);
  irbnav::tools::CommandAction listen = irbnav::tools::addListenCommand(app);
  irbnav::tools::CommandAction send_imu = irbnav::tools::addSendImuCommand(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    // CLI11 returns 0 for --help and --version; every real parse error becomes exit code 2.
    return rc == 0 ? 0 : 2;
  }
  if (app.got_subcommand("selfcheck")) return selfcheck();
  if (app.got_subcommand("decode")) return decode();
  if (app.got_subcommand("devices")) return devices();
  if (app.got_subcommand("info")) return info();
  if (app.got_subcommand("capture")) return capture();
  if (app.got_subcommand("emulate")) return emulate();
  if (app.got_subcommand("phone")) return phone();
  if (app.got_subcommand("replay")) return replay();
  if (app.got_subcommand("fixes")) return fixes();
  if (app.got_subcommand("eval")) return eval();
  if (app.got_subcommand("sim")) return sim();
  if (app.got_subcommand("table")) return table();
  if (app.got_subcommand("demo")) return demo();
  if (app.got_subcommand("import-tyrex")) return import_tyrex();
  if (app.got_subcommand("denoise")) return denoise();
  if (app.got_subcommand("noise")) return noise();
  if (app.got_subcommand("stream-lags")) return stream_lags();
  if (app.got_subcommand("run")) return run();
  if (app.got_subcommand("send-fix")) return send_fix();
  if (app.got_subcommand("listen")) return listen();
  if (app.got_subcommand("send-imu")) return send_imu();
  std::fprintf(stderr, "irbnav: no command given (try --help)\n");
  return 2;
}
