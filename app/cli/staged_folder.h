// An output folder written as a whole (docs/cli.md "Output folders"): two
// runs into one folder at the same time leave one run's complete output,
// never a mix of both (issue 25: two `report` runs mixed their figures, two
// `simulate` runs left one seed's dataset beside the other's truth).
//
//   CheckOutput(out, inputs, OutputKind::kFolder);   // first, as before
//   StagedFolder staged(out);                        // before any file is written
//   ... every file of the run written below staged.path() ...
//   ThrowIfError(staged.Commit(), kExitFailure);     // the files move in
//
// The staging folder is a hidden sibling, <ancestor>/.robocal-staging-<name>-
// <pid>-<k>, in the nearest existing ancestor of the output (the same file
// system, so that rename(2) moves a file in one step). Commit
//   1. creates the output folder (and its parents) when missing,
//   2. takes an exclusive flock(2) on it (runs committing at once wait for
//      each other: one after the other, never interleaved),
//   3. renames every staged file onto its place (subfolders created), files
//      of the output the run does not write are left alone,
//   4. removes the staging folder and releases the lock,
// so the output holds the later run's files whole. A run that fails (its
// StagedFolder destroyed without Commit) removes the staging folder: nothing
// reaches the output and no folder is created. A staging folder left by a
// killed run is removed by the next StagedFolder of the same output once its
// process is gone.
#pragma once

#include <string>
#include <vector>

#include "robocal/sensor_kind_registry.h"
#include "robocal/status.h"

namespace robocal::cli {

class StagedFolder {
 public:
  // Creates the staging folder for `output` (a folder path); throws
  // CommandError(kExitFailure) naming it when it cannot be created.
  explicit StagedFolder(const std::string& output);
  ~StagedFolder();
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;

  // Where the run writes: the staging folder (absolute).
  const std::string& path() const { return staging_; }
  // The output folder as given.
  const std::string& output() const { return output_; }
  // `file` below path() as the same file below output() (for messages and
  // for paths written into the outputs); other paths unchanged.
  std::string Published(const std::string& file) const;

  // Moves the staged files into the output (see above). An error names the
  // output and the file that could not be moved; the files moved before it
  // stay (they are whole), the staging folder is removed.
  Status Commit();

 private:
  std::string output_;
  std::string staging_;
  bool committed_ = false;
};

// Writes each of `files` (names relative to the output folder) below
// staged.path(); an error names the file.
Status WriteStagedFiles(const StagedFolder& staged, const std::vector<KindOutputFile>& files);

}  // namespace robocal::cli
