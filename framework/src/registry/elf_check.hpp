#pragma once
// The ELF header check run on a plugin library before dlopen (elf_check.cpp).
#include <boost/filesystem/path.hpp>
#include <string>

namespace grainlab::detail {

// "" when the file is a whole 64-bit ELF file, else what is wrong ("is not an ELF file").
std::string elf_problem(const boost::filesystem::path& file);

}  // namespace grainlab::detail
