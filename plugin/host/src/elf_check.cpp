#include "nurbs_plugin/elf_check.hpp"

#include <elf.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <vector>

namespace nurbs_plugin {
namespace {

#if defined(__x86_64__)
constexpr int kThisMachine = EM_X86_64;
#elif defined(__aarch64__)
constexpr int kThisMachine = EM_AARCH64;
#else
constexpr int kThisMachine = -1;  // not checked
#endif

std::string machine_name(int machine) {
  switch (machine) {
    case EM_X86_64: return "x86-64";
    case EM_AARCH64: return "aarch64";
    case EM_386: return "i386";
    case EM_ARM: return "32-bit ARM";
    case EM_RISCV: return "RISC-V";
    case EM_PPC64: return "ppc64";
    default: return "ELF machine " + std::to_string(machine);
  }
}

/// Reads n bytes at offset: false if the file ends first.
bool read_at(int fd, void* out, std::size_t n, std::uint64_t offset) {
  auto* p = static_cast<char*>(out);
  while (n) {
    const ssize_t r = ::pread(fd, p, n, static_cast<off_t>(offset));
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return false;
    p += r, n -= static_cast<std::size_t>(r), offset += static_cast<std::uint64_t>(r);
  }
  return true;
}

std::string past_end(const std::string& what, std::uint64_t end, std::uint64_t size) {
  return what + " ends at byte " + std::to_string(end) + " of a file of " + std::to_string(size) +
         " bytes: the file is truncated (an interrupted copy?)";
}

std::string check(int fd, std::uint64_t size) {
  Elf64_Ehdr h{};
  if (size < EI_NIDENT || !read_at(fd, h.e_ident, EI_NIDENT, 0) || std::memcmp(h.e_ident, ELFMAG, SELFMAG) != 0)
    return "not an ELF file, so no shared library";
  if (h.e_ident[EI_CLASS] != ELFCLASS64) return "a 32-bit ELF file; this tool loads 64-bit libraries";
  if (h.e_ident[EI_DATA] != ELFDATA2LSB) return "a big-endian ELF file; this tool is little-endian";
  if (size < sizeof h || !read_at(fd, &h, sizeof h, 0)) return past_end("its ELF header", sizeof h, size);
  if (kThisMachine >= 0 && h.e_machine != kThisMachine)
    return "built for " + machine_name(h.e_machine) + ", and this tool runs on " + machine_name(kThisMachine) +
           " (rebuild it for this machine)";
  if (h.e_type != ET_DYN) return "an ELF file of type " + std::to_string(h.e_type) + ", not a shared library";
  if (h.e_phentsize != sizeof(Elf64_Phdr)) return "program headers of " + std::to_string(h.e_phentsize) + " bytes";
  const std::uint64_t headers_end = h.e_phoff + std::uint64_t{h.e_phnum} * sizeof(Elf64_Phdr);
  if (h.e_phoff > size || headers_end > size) return past_end("its program header table", headers_end, size);
  std::vector<Elf64_Phdr> ph(h.e_phnum);
  if (!ph.empty() && !read_at(fd, ph.data(), ph.size() * sizeof(Elf64_Phdr), h.e_phoff))
    return past_end("its program header table", headers_end, size);
  for (std::size_t i = 0; i < ph.size(); ++i) {
    if (ph[i].p_type != PT_LOAD && ph[i].p_type != PT_DYNAMIC) continue;
    const std::uint64_t end = ph[i].p_offset + ph[i].p_filesz;
    if (end < ph[i].p_offset || end > size) return past_end("its segment " + std::to_string(i), end, size);
  }
  const std::uint64_t sections_end = h.e_shoff + std::uint64_t{h.e_shnum} * h.e_shentsize;
  if (h.e_shoff != 0 && (h.e_shoff > size || sections_end > size))
    return past_end("its section header table", sections_end, size);
  return "";
}

}  // namespace

std::string elf_fault(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return std::string("cannot read the plug-in: ") + std::strerror(errno);
  struct stat st {};
  const std::string why = ::fstat(fd, &st) != 0 ? std::string("cannot read the plug-in: ") + std::strerror(errno)
                                                : check(fd, static_cast<std::uint64_t>(st.st_size));
  ::close(fd);
  return why;
}

}  // namespace nurbs_plugin
