// A plugin built with legd_add_controller_plugin exports its entry point and nothing
// else: dlsym finds no internal symbol, and the ELF dynamic symbol table defines exactly
// one symbol.
#include <dlfcn.h>
#include <elf.h>
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <vector>

#include "test_util.hpp"

namespace {

// Symbols a shared object defines and exports (its .dynsym, defined, global/weak/unique,
// default or protected visibility).
std::set<std::string> exported_symbols(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::vector<char> bytes((std::istreambuf_iterator<char>(in)),
                                std::istreambuf_iterator<char>());
  std::set<std::string> names;
  if (bytes.size() < sizeof(Elf64_Ehdr)) {
    ADD_FAILURE() << path << ": too short for an ELF file";
    return names;
  }
  Elf64_Ehdr eh;
  std::memcpy(&eh, bytes.data(), sizeof(eh));
  if (std::memcmp(eh.e_ident, ELFMAG, SELFMAG) != 0 || eh.e_ident[EI_CLASS] != ELFCLASS64) {
    ADD_FAILURE() << path << ": not a 64-bit ELF file";
    return names;
  }
  const auto section = [&](std::size_t i) {
    Elf64_Shdr sh;
    std::memcpy(&sh, bytes.data() + eh.e_shoff + i * eh.e_shentsize, sizeof(sh));
    return sh;
  };
  for (std::size_t i = 0; i < eh.e_shnum; ++i) {
    const Elf64_Shdr sh = section(i);
    if (sh.sh_type != SHT_DYNSYM) continue;
    const Elf64_Shdr strtab = section(sh.sh_link);
    for (std::size_t k = 0; k < sh.sh_size / sizeof(Elf64_Sym); ++k) {
      Elf64_Sym sym;
      std::memcpy(&sym, bytes.data() + sh.sh_offset + k * sizeof(Elf64_Sym), sizeof(sym));
      const unsigned bind = ELF64_ST_BIND(sym.st_info);
      const unsigned vis = ELF64_ST_VISIBILITY(sym.st_other);
      if (sym.st_shndx == SHN_UNDEF || sym.st_name == 0) continue;
      if (bind != STB_GLOBAL && bind != STB_WEAK && bind != STB_GNU_UNIQUE) continue;
      if (vis != STV_DEFAULT && vis != STV_PROTECTED) continue;
      const std::string name = bytes.data() + strtab.sh_offset + sym.st_name;
#if defined(LEGD_UBSAN)
      // UBSan's -fsanitize=function gives every function type called through a pointer a
      // typeinfo of default visibility (_ZTIF..., its name _ZTSF...): the sanitizer's
      // symbols, not the plugin's (LEGD_UBSAN: cmake/LegdSanitize.cmake).
      if (name.rfind("_ZTIF", 0) == 0 || name.rfind("_ZTSF", 0) == 0) continue;
#endif
      names.insert(name);
    }
  }
  return names;
}

TEST(Visibility, InternalSymbolIsNotFoundByDlsym) {
  void* handle = dlopen(legd::controller::test::kJointPd, RTLD_NOW | RTLD_LOCAL);
  ASSERT_NE(handle, nullptr) << dlerror();
  EXPECT_NE(dlsym(handle, LEGD_CONTROLLER_ENTRY_SYMBOL), nullptr);  // the control
  EXPECT_EQ(dlsym(handle, "legd_test_joint_pd_internal_symbol"), nullptr);
  dlclose(handle);
}

TEST(Visibility, JointPdExportsOnlyTheEntryPoint) {
  // joint_pd uses yaml-cpp and std:: templates, whose instantiations -fvisibility=hidden
  // alone would export; plugin.map keeps them local.
  EXPECT_EQ(exported_symbols(legd::controller::test::kJointPd),
            std::set<std::string>{LEGD_CONTROLLER_ENTRY_SYMBOL});
}

TEST(Visibility, EveryOtherTestPluginExportsOnlyItsEntryPoint) {
  for (const char* path : {LEGD_TEST_PLUGIN_C_DAMPING, LEGD_TEST_PLUGIN_BAD_ABI_VERSION,
                           LEGD_TEST_PLUGIN_BAD_STATE_SIZE, LEGD_TEST_PLUGIN_BAD_NULL_FUNCTION,
                           LEGD_TEST_PLUGIN_BAD_NULL_TABLE, LEGD_TEST_PLUGIN_BAD_PARAM_TABLE,
                           LEGD_TEST_PLUGIN_BAD_PARAM_DEFAULT}) {
    EXPECT_EQ(exported_symbols(path), std::set<std::string>{LEGD_CONTROLLER_ENTRY_SYMBOL}) << path;
  }
  // Built without the version script (NO_ENTRY): its one exported function is visible.
  EXPECT_EQ(exported_symbols(LEGD_TEST_PLUGIN_BAD_NO_ENTRY),
            std::set<std::string>{"legd_controller_entry_misspelt"});
}

TEST(Visibility, TwoLocalLoadsDoNotShareTheirSymbols) {
  // RTLD_LOCAL: a plugin's entry point is not visible to the global lookup.
  const auto plugin = legd::controller::ControllerPlugin::load(legd::controller::test::kJointPd);
  EXPECT_EQ(dlsym(RTLD_DEFAULT, LEGD_CONTROLLER_ENTRY_SYMBOL), nullptr);
}

}  // namespace

namespace {

TEST(Visibility, LastReleaseUnloadsThePlugin) {
  // No STB_GNU_UNIQUE symbol pins it (plugin.map keeps them local), so a host can unload
  // and reload a plugin.
  const char* path = legd::controller::test::kJointPd;
  {
    auto c = legd::controller::test::configured_joint_pd();
    void* probe = dlopen(path, RTLD_NOW | RTLD_LOCAL | RTLD_NOLOAD);  // adds a reference
    EXPECT_NE(probe, nullptr) << "not loaded while in use";
    if (probe != nullptr) dlclose(probe);
  }
  void* after = dlopen(path, RTLD_NOW | RTLD_LOCAL | RTLD_NOLOAD);
  EXPECT_EQ(after, nullptr) << "still mapped after release";
  if (after != nullptr) dlclose(after);
}

}  // namespace
