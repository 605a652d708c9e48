// Output that is all there or not there: nothing a report writes is ever seen half-written.
//   - WriteFileAtomic: one file, written under a temporary name beside it and renamed into place.
//   - OutputFiles: a set of files, all written aside first and renamed into place only when every one
//     of them is written; a failure (unwritable directory, full disk) removes the temporaries.
//   - StagedDirectory: a whole directory, built in a hidden temporary sibling and swapped into place
//     by Publish() in one rename (an atomic exchange where the file system supports it).
// Every failure throws std::runtime_error naming the file or directory.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace tb::reporting {

// Writes `bytes` to "<path>.tmp<pid>" and renames it to `path` (creating no directories). On failure
// the temporary is removed and `path` is as it was.
void WriteFileAtomic(const std::string& path, const std::string& bytes);

class OutputFiles {
 public:
  void Add(const std::string& path, std::string bytes);
  // Creates missing parent directories, writes the temporaries, renames them into place.
  void Commit();
  const std::vector<std::pair<std::string, std::string>>& files() const { return files_; }

 private:
  std::vector<std::pair<std::string, std::string>> files_;
};

// A directory written in full before it replaces `out_dir`:
//   StagedDirectory stage(out_dir, "report.md");  // the temporary ".<name>.tmp-<pid>-<n>" beside out_dir
//   ... write into stage.path() ...
//   stage.Publish();                              // out_dir is now the new one
// Destroyed unpublished (an exception), the temporary is removed and out_dir is untouched. An existing
// out_dir is replaced only if it is empty or holds `marker` (so a mistyped path cannot wipe an unrelated
// directory). Temporaries left by a writer that was killed (its process is gone) are removed first.
class StagedDirectory {
 public:
  StagedDirectory(const std::string& out_dir, std::string marker);
  ~StagedDirectory();
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;

  const std::filesystem::path& path() const { return tmp_; }  // write here
  const std::filesystem::path& out() const { return out_; }   // absolute, normalised out_dir
  void Publish();

 private:
  std::filesystem::path out_, tmp_;
  std::string marker_;
  bool published_ = false;
};

}  // namespace tb::reporting
