#include "nurbs_io/output_file.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>

#include "nurbs_io/tool_stdout.hpp"

namespace nurbs_io {

std::string resolved_path(const std::string& path) {
  std::error_code ec;
  const auto p = std::filesystem::weakly_canonical(std::filesystem::path(path), ec);
  return ec ? path : p.string();
}

void refuse_collisions(const std::vector<std::pair<std::string, std::string>>& outputs,
                       const std::vector<std::string>& inputs) {
  std::map<std::string, std::string> taken;  // resolved path -> what it is
  for (const auto& in : inputs) taken.emplace(resolved_path(in), "the input file '" + in + "'");
  for (const auto& [option, path] : outputs) {
    const auto [it, fresh] = taken.emplace(resolved_path(path), "the " + option + " file");
    if (!fresh) throw OutputError(option + ": '" + path + "' is " + it->second + "; refusing to write over it");
  }
}

namespace {

/// Whether path names something other than a regular file (a device, a FIFO): written in place.
bool special_file(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode);
}

}  // namespace

OutputFile::OutputFile(std::string path, std::string option) : path_(std::move(path)), option_(std::move(option)) {
  const std::string opened = tool_output_path(path_);  // "/dev/stdout" is the tool's, not a plug-in's
  in_place_ = opened != path_ || special_file(opened);
  temp_ = in_place_ ? opened : path_ + ".tmp-" + std::to_string(::getpid());
  out_.open(temp_, std::ios::binary | std::ios::trunc);
  if (!out_) throw OutputError(option_ + ": cannot write '" + path_ + "' (" + std::strerror(errno) + ")");
}

OutputFile::~OutputFile() {
  if (!committed_ && !in_place_ && !temp_.empty()) {
    out_.close();
    std::remove(temp_.c_str());
  }
}

void OutputFile::commit() {
  out_.flush();
  out_.close();
  if (!out_) throw OutputError(option_ + ": cannot write '" + path_ + "' (a write failed: disk full?)");
  if (!in_place_ && std::rename(temp_.c_str(), path_.c_str()) != 0)
    throw OutputError(option_ + ": cannot write '" + path_ + "' (" + std::strerror(errno) + ")");
  committed_ = true;
}

void write_file(const std::string& path, const std::string& text, const std::string& option) {
  OutputFile f(path, option);
  f.stream() << text;
  f.commit();
}

}  // namespace nurbs_io
