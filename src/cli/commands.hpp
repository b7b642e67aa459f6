// Subcommands of `plumbline`. Each parses its arguments into the core's Options and calls the
// core; exit codes: 0 success, 2 bad input or failure (message on stderr), 1 usage.
#pragma once

#include <string>

namespace plumbline::cli {

int RunInfo(int argc, char** argv);
int RunSynth(int argc, char** argv);
int RunRegister(int argc, char** argv);
int RunQuery(int argc, char** argv);
int RunPlanes(int argc, char** argv);
int RunMeasure(int argc, char** argv);
int RunEval(int argc, char** argv);
int RunTexture(int argc, char** argv);
int RunEvalTexture(int argc, char** argv);  // plumbline eval texture ...
int RunInspect(int argc, char** argv);
int RunReport(int argc, char** argv);
int RunNew(int argc, char** argv);
int RunRelink(int argc, char** argv);
int RunMap(int argc, char** argv);
int RunPlace(int argc, char** argv);
int RunAddFlight(int argc, char** argv);
int RunHistory(int argc, char** argv);
int RunEvalClicks(int argc, char** argv);  // plumbline eval clicks ...
int RunEvalClickFaults(int argc, char** argv);

// Prints "plumbline <command>: error: <message>" on stderr and returns 2.
int Fail(const char* command, const std::string& message);

}  // namespace plumbline::cli
