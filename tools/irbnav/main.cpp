// irbnav: the command line of the navigation core. Exit codes: 0 success, 1 a check failed,
// 2 bad usage (CLI11's parse errors, with the option and what was expected).
#include <cstdio>
#include <exception>
#include <system_error>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "irbnav/platform/posix/standard_streams.hpp"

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
  irbnav::tools::CommandAction lever_arm = irbnav::tools::addLeverArmCommand(app);
  irbnav::tools::CommandAction steps = irbnav::tools::addStepsCommand(app);
  irbnav::tools::CommandAction run = irbnav::tools::addRunCommand(app);
  irbnav::tools::CommandAction send_fix = irbnav::tools::addSendFixCommand(app);
  irbnav::tools::CommandAction listen = irbnav::tools::addListenCommand(app);
  irbnav::tools::CommandAction send_imu = irbnav::tools::addSendImuCommand(app);

  irbnav::platform::posix::ignoreBrokenPipe();  // a closed pipe is a reported error (EPIPE), not a silent death
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    // CLI11 returns 0 for --help and --version; every real parse error becomes exit code 2.
    return rc == 0 ? 0 : 2;
  }
  int rc = -1;
  try {
    if (app.got_subcommand("selfcheck")) rc = selfcheck();
    else if (app.got_subcommand("decode")) rc = decode();
    else if (app.got_subcommand("devices")) rc = devices();
    else if (app.got_subcommand("info")) rc = info();
    else if (app.got_subcommand("capture")) rc = capture();
    else if (app.got_subcommand("emulate")) rc = emulate();
    else if (app.got_subcommand("phone")) rc = phone();
    else if (app.got_subcommand("replay")) rc = replay();
    else if (app.got_subcommand("fixes")) rc = fixes();
    else if (app.got_subcommand("eval")) rc = eval();
    else if (app.got_subcommand("sim")) rc = sim();
    else if (app.got_subcommand("table")) rc = table();
    else if (app.got_subcommand("demo")) rc = demo();
    else if (app.got_subcommand("import-tyrex")) rc = import_tyrex();
    else if (app.got_subcommand("denoise")) rc = denoise();
    else if (app.got_subcommand("noise")) rc = noise();
    else if (app.got_subcommand("stream-lags")) rc = stream_lags();
    else if (app.got_subcommand("lever-arm")) rc = lever_arm();
    else if (app.got_subcommand("steps")) rc = steps();
    else if (app.got_subcommand("run")) rc = run();
    else if (app.got_subcommand("send-fix")) rc = send_fix();
    else if (app.got_subcommand("listen")) rc = listen();
    else if (app.got_subcommand("send-imu")) rc = send_imu();
  } catch (const std::system_error& e) {
    // fmt throws when a write to a stream fails (a full disk, a closed pipe): reported, never an abort.
    std::fprintf(stderr, "irbnav: writing the output failed (disk full or output closed): %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "irbnav: internal error: %s\n", e.what());
    return 1;
  }
  if (rc >= 0) {
    // Whatever the command wrote to standard output must have reached it: a full disk or a closed pipe is exit 1
    // (said here unless the command failed already, and said why).
    std::string err;
    if (!irbnav::platform::posix::flushStandardOutput(err) && rc == 0) {
      std::fprintf(stderr, "irbnav: %s\n", err.c_str());
      return 1;
    }
    return rc;
  }
  std::fprintf(stderr, "irbnav: no command given (try --help)\n");
  return 2;
}
