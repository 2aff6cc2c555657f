#include "hil/elf_check.h"

#include <elf.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "hil/avr_sim.h"

namespace mearm::hil {

namespace {

constexpr std::size_t kFlashBytes = 32 * 1024;  // ATmega328P

template <class T>
bool ReadAt(const std::string& bytes, std::uint64_t offset, T* out) {
  if (offset > bytes.size() || bytes.size() - offset < sizeof(T)) return false;
  std::memcpy(out, bytes.data() + offset, sizeof(T));
  return true;
}

bool Inside(const std::string& bytes, std::uint64_t offset, std::uint64_t size) {
  return offset <= bytes.size() && size <= bytes.size() - offset;
}

std::string HeaderProblem(const std::string& bytes, Elf32_Ehdr* h) {
  if (bytes.size() < 4 || std::memcmp(bytes.data(), ELFMAG, SELFMAG) != 0) return "not an ELF file";
  if (!ReadAt(bytes, 0, h)) return "an ELF cut short in its header";
  if (h->e_ident[EI_CLASS] != ELFCLASS32 || h->e_ident[EI_DATA] != ELFDATA2LSB) return "not a 32-bit little-endian ELF";
  if (h->e_machine != EM_AVR) return "an ELF for machine " + std::to_string(h->e_machine) + ", not the AVR (83)";
  if (h->e_shentsize != sizeof(Elf32_Shdr) || h->e_shnum == 0 || h->e_shstrndx >= h->e_shnum) {
    return "its section table is malformed";
  }
  if (h->e_phnum > 0 && h->e_phentsize != sizeof(Elf32_Phdr)) return "its program headers are malformed";
  if (!Inside(bytes, h->e_shoff, std::uint64_t{h->e_shnum} * sizeof(Elf32_Shdr)) ||
      !Inside(bytes, h->e_phoff, std::uint64_t{h->e_phnum} * sizeof(Elf32_Phdr))) {
    return "cut short: its headers run past the end of the file";
  }
  return "";
}

// Every name at `index` of a string table [offset, offset + size) ends inside it.
bool NameInside(const std::string& bytes, const Elf32_Shdr& table, std::uint32_t index) {
  if (index >= table.sh_size) return false;
  return std::memchr(bytes.data() + table.sh_offset + index, '\0', table.sh_size - index) != nullptr;
}

std::string SymbolsProblem(const std::string& bytes, const Elf32_Ehdr& h, const Elf32_Shdr& symtab) {
  if (symtab.sh_link >= h.e_shnum || symtab.sh_entsize != sizeof(Elf32_Sym)) return "its symbol table is malformed";
  Elf32_Shdr names{};
  ReadAt(bytes, h.e_shoff + std::uint64_t{symtab.sh_link} * sizeof(Elf32_Shdr), &names);
  if (names.sh_type != SHT_STRTAB || !Inside(bytes, names.sh_offset, names.sh_size)) return "its symbol names are malformed";
  for (std::uint64_t k = 0; k < symtab.sh_size / sizeof(Elf32_Sym); ++k) {
    Elf32_Sym s{};
    if (!ReadAt(bytes, symtab.sh_offset + k * sizeof(Elf32_Sym), &s) || (s.st_name && !NameInside(bytes, names, s.st_name))) {
      return "symbol " + std::to_string(k) + " is malformed";
    }
  }
  return "";
}

std::string SectionsProblem(const std::string& bytes, const Elf32_Ehdr& h) {
  Elf32_Shdr names{};
  ReadAt(bytes, h.e_shoff + std::uint64_t{h.e_shstrndx} * sizeof(Elf32_Shdr), &names);
  if (names.sh_type != SHT_STRTAB || !Inside(bytes, names.sh_offset, names.sh_size)) return "its section names are malformed";
  for (int i = 0; i < h.e_shnum; ++i) {
    Elf32_Shdr s{};
    ReadAt(bytes, h.e_shoff + std::uint64_t(i) * sizeof(Elf32_Shdr), &s);
    if (!NameInside(bytes, names, s.sh_name) && i != 0) return "section " + std::to_string(i) + " has no name";
    if (s.sh_type != SHT_NOBITS && !Inside(bytes, s.sh_offset, s.sh_size)) {
      return "cut short: section " + std::to_string(i) + " runs past the end of the file";
    }
    if (s.sh_type == SHT_SYMTAB) {
      const std::string problem = SymbolsProblem(bytes, h, s);
      if (!problem.empty()) return problem;
    }
  }
  return "";
}

std::string ProgramProblem(const std::string& bytes, const Elf32_Ehdr& h) {
  std::uint64_t flash = 0;
  for (int i = 0; i < h.e_phnum; ++i) {
    Elf32_Phdr p{};
    ReadAt(bytes, h.e_phoff + std::uint64_t(i) * sizeof(Elf32_Phdr), &p);
    if (p.p_type != PT_LOAD) continue;
    if (!Inside(bytes, p.p_offset, p.p_filesz)) return "cut short: its program runs past the end of the file";
    if (p.p_paddr < 0x800000) flash += p.p_filesz;  // AVR: data and EEPROM images live at 0x800000 and above
  }
  if (flash == 0) return "it holds no program";
  if (flash > kFlashBytes) return std::to_string(flash) + " bytes of program, more than the ATmega328P's 32 KiB of flash";
  return "";
}

}  // namespace

std::string AvrElfProblem(const std::string& bytes) {
  Elf32_Ehdr h{};
  std::string problem = HeaderProblem(bytes, &h);
  if (problem.empty()) problem = SectionsProblem(bytes, h);
  if (problem.empty()) problem = ProgramProblem(bytes, h);
  return problem;
}

void CheckAvrElf(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw HilError(path + ": is a folder: give the firmware's ELF file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw HilError(path + ": cannot read it");
  const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  const std::string problem = AvrElfProblem(bytes);
  if (!problem.empty()) {
    throw HilError(path + ": not an ATmega328P firmware ELF (" + problem +
                   "): give the build's firmware/mearm_fw.elf or one built the same way");
  }
}

}  // namespace mearm::hil
