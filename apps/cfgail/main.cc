// cfgail: goal-conditioned imitation learning with counterfactual data from a structural causal
// model. Entry point: subcommands, and one error path: one line on stderr, exit code 1 for bad
// input (arguments, files, the OS refusing a path), 2 for an internal fault.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <new>
#include <string>

#include "cfgail/core/error.h"
#include "cfgail/nn/blas.h"
#include "commands.h"

namespace {

// the call as one shell line: "cfgail" and each argument, quoted where a shell would split it
std::string CommandLine(int argc, char** argv) {
  std::string line = "cfgail";
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (!arg.empty() && arg.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                              "0123456789-_=.,/:+@%") == std::string::npos) {
      line += " " + arg;
      continue;
    }
    line += " '";
    for (const char c : arg) line += c == '\'' ? std::string("'\\''") : std::string(1, c);
    line += "'";
  }
  return line;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "cfgail: learn goal-conditioned robot policies from a few demonstrations, with rewards\n"
      "improved by counterfactual data from a structural causal model (cf-goalgail), beside the\n"
      "GoalGAIL and DDPG+HER baselines, on MuJoCo Fetch tasks.\n"
      "Run `cfgail train` alone for the full method on FetchPush from 10 recorded demos."};
  app.require_subcommand(1);
  cfgail::app::AddDemosCommand(app);
  cfgail::app::AddInspectCommand(app);
  cfgail::app::AddTrainCommand(app, CommandLine(argc, argv));
  cfgail::app::AddEvalCommand(app);
  cfgail::app::AddRefitCommand(app);
  cfgail::app::AddBenchCommand(app);
  cfgail::app::AddRenderCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // a bad command line is bad input: one line, exit 1
    std::fprintf(stderr, "cfgail: error: %s (see cfgail --help)\n", e.what());
    return 1;
  } catch (const cfgail::Error& e) {
    std::fprintf(stderr, "cfgail: error: %s\n", e.what());
    return 1;
  } catch (const std::filesystem::filesystem_error& e) {
    // the OS refused a path (permissions, a file where a folder should be, a full disk)
    std::fprintf(stderr, "cfgail: error: %s\n", e.what());
    return 1;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "cfgail: error: out of memory (a size in the config too large?)\n");
    return 1;
  } catch (const std::exception& e) {
    // LibTorch out of memory: its first line, without the backtrace that follows
    const std::string what = e.what();
    if (what.find("can't allocate memory") != std::string::npos) {
      std::fprintf(stderr,
                   "cfgail: error: out of memory: %s (a size in the config too large for "
                   "this machine?)\n",
                   what.substr(0, what.find('\n')).c_str());
      return 1;
    }
    // oneDNN refusing bfloat16 products (e.g. under DNNL_MAX_CPU_ISA=AVX2) says only this
    if (std::string(e.what()).find("could not create a primitive descriptor") !=
        std::string::npos) {
      std::fprintf(stderr,
                   "cfgail: error: LibTorch's oneDNN could not compute a product here (bf16 "
                   "products: %s; DNNL_MAX_CPU_ISA=%s): with bf16=true, train in float32, or set "
                   "CFGAIL_NO_NATIVE_BF16=1 to take the emulated path\n",
                   cfgail::nn::Bf16ProductPath().text.c_str(),
                   std::getenv("DNNL_MAX_CPU_ISA") ? std::getenv("DNNL_MAX_CPU_ISA") : "unset");
      return 1;
    }
    std::fprintf(stderr, "cfgail: internal error: %s\n", e.what());
    return 2;
  }
  return 0;
}
