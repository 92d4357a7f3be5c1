#pragma once
// The files of a command. Inputs are read whole (a UTF-8 byte-order mark dropped). Where a command
// may write is checked before its work starts, and every output is written
// to "<path>.partial-<pid>" beside the target, renamed onto it when complete and removed on any
// error, so that a failed or killed command never leaves a half-written file under the final
// name nor replaces an input, a device or the checkpoint.
#include <string>
#include <vector>

namespace roughgas {

enum class OutputKind { file, directory };

// A path the command reads, named as the message names it ("the scenario", "--data").
struct InputPath {
  std::string role;
  std::string path;
};

// The text of an input file without a leading UTF-8 byte-order mark. Throws InputError
// "cannot read WHAT 'PATH': REASON" for a missing file, a folder or a read error.
std::string read_text_file(const std::string& path, const std::string& what);

// Throws InputError naming `option`, `path` and what is allowed when the output would replace an
// existing non-regular file (a device, a folder; for a directory output, a non-folder) or one of
// `inputs`, or when its folder does not exist or is not writable. A missing directory output is
// allowed where its nearest existing folder is writable (it is made).
void check_output(const std::string& option, const std::string& path, OutputKind kind,
                  const std::vector<InputPath>& inputs);

// The temporary name of an output of this process: "<path>.partial-<pid>".
std::string temporary_path(const std::string& path);

// Removes the temporary files "<path>.partial-<pid>" that processes no longer alive left
// beside `path` (a killed run's litter); those of live processes stay.
void remove_stale_partials(const std::string& path);

// Writes `bytes` (a text, an HDF5 image) to `path` through its temporary file, first removing the
// temporary files dead processes left beside it (remove_stale_partials); on any error the
// temporary file is removed, `path` is left as it was and InputError gives the reason. Under MPI
// only rank 0 writes (core/ensemble.hpp); on the other ranks it does nothing.
void write_file(const std::string& path, const std::string& bytes);

// Runs a report's plotting script as `python script folder`, without a shell (no character of the
// paths is interpreted), and waits for it. Throws InputError naming the command and the Debian
// packages the scripts need where it cannot start or exits with a failure.
void run_plot_script(const std::string& python, const std::string& script, const std::string& folder);

}  // namespace roughgas
