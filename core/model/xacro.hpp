#pragma once
/// Our own xacro expander (Debian ships no xacro tool). Supports the subset that real robot
/// descriptions use: property, macro (parameters, defaults, *block parameters), include with
/// $(find pkg), ${...} expressions, if/unless, arg with $(arg name). Anything else is an error
/// naming the file and line.

#include <filesystem>
#include <map>
#include <string>

#include "core/model/package_resolver.hpp"

namespace hg {

struct XacroSettings {
  std::map<std::string, std::string> args;  ///< --arg name:=value overrides of xacro:arg
};

/// Expands `file` into plain URDF XML text. Throws LoadError naming the file and line.
std::string expandXacro(const std::filesystem::path& file, const PackageResolver& resolver,
                        const XacroSettings& settings = {});

}  // namespace hg
