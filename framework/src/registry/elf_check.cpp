// What dlopen would map must lie inside the file: a truncated library (a copy cut short, a
// full disk) is mapped past its end and the process dies of SIGBUS in the loader with no
// message. Checked from the ELF headers before any loading: the program headers' segments
// and the section header table within the file's size.
#include "elf_check.hpp"

#include <elf.h>

#include <boost/filesystem/fstream.hpp>
#include <cstdint>
#include <cstring>

namespace grainlab::detail {

std::string elf_problem(const boost::filesystem::path& file) {
  boost::filesystem::ifstream in(file, std::ios::binary);
  if (!in) return "cannot be read";
  in.seekg(0, std::ios::end);
  const auto size = static_cast<std::uint64_t>(in.tellg());
  in.seekg(0);
  Elf64_Ehdr h{};
  if (size < sizeof h || !in.read(reinterpret_cast<char*>(&h), sizeof h)) return "is too short for an ELF header";
  if (std::memcmp(h.e_ident, ELFMAG, SELFMAG) != 0) return "is not an ELF file";
  if (h.e_ident[EI_CLASS] != ELFCLASS64) return "is not a 64-bit ELF file";
  const std::uint64_t section_end = h.e_shoff + std::uint64_t(h.e_shnum) * h.e_shentsize;
  if (section_end > size)
    return "is truncated (its section table ends at byte " + std::to_string(section_end) + " of " +
           std::to_string(size) + ")";
  for (int k = 0; k < h.e_phnum; ++k) {
    Elf64_Phdr ph{};
    in.seekg(std::streamoff(h.e_phoff + std::uint64_t(k) * h.e_phentsize));
    if (!in.read(reinterpret_cast<char*>(&ph), sizeof ph)) return "is truncated (in its program headers)";
    if (ph.p_type == PT_LOAD && ph.p_offset + ph.p_filesz > size)
      return "is truncated (a segment ends at byte " + std::to_string(ph.p_offset + ph.p_filesz) + " of " +
             std::to_string(size) + ")";
  }
  return "";
}

}  // namespace grainlab::detail
