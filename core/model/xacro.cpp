#include "core/model/xacro.hpp"

#include <tinyxml2.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <variant>
#include <vector>

#include "core/common/error.hpp"
#include "core/model/xacro_expression.hpp"

namespace hg {
namespace fs = std::filesystem;
namespace {

using tinyxml2::XMLAttribute;
using tinyxml2::XMLElement;
using tinyxml2::XMLNode;

constexpr int kMaxDepth = 100;      // nesting of macro calls, includes and block insertions
constexpr size_t kShownFrames = 4;  // macro call frames quoted in an error message
using xacro::closingParen;
using xacro::evaluate;
using xacro::ExprError;
using xacro::isIdentifier;
using xacro::isSpace;
using xacro::literal;
using xacro::toCondition;
using xacro::toText;
using xacro::trim;
using xacro::Value;

// ---------------------------------------------------------------------------------------------
// The document side: files, scopes, macros, blocks.

bool isXacroUri(std::string_view uri) {
  return uri.find("ros.org/wiki/xacro") != std::string_view::npos ||
         uri.find("wiki.ros.org/xacro") != std::string_view::npos;
}

/// Whether `prefix` names the xacro namespace where `node` stands ("xacro" always does).
bool isXacroPrefix(const XMLNode& node, const std::string& prefix) {
  if (prefix == "xacro") return true;
  const std::string attribute = "xmlns:" + prefix;
  for (const XMLNode* n = &node; n; n = n->Parent())
    if (const XMLElement* element = n->ToElement())
      if (const char* uri = element->Attribute(attribute.c_str())) return isXacroUri(uri);
  return false;
}

/// The xacro prefix of a qualified name, if it has one.
std::optional<std::string> xacroPrefix(const XMLElement& element, std::string_view qualified) {
  const auto colon = qualified.find(':');
  if (colon == std::string_view::npos) return std::nullopt;
  std::string prefix(qualified.substr(0, colon));
  if (prefix == "xmlns" || !isXacroPrefix(element, prefix)) return std::nullopt;
  return prefix;
}

/// One parsed input file, kept alive while its macros may still be called.
struct SourceFile {
  fs::path path;
  tinyxml2::XMLDocument doc{true, tinyxml2::PRESERVE_WHITESPACE};
};

struct Scope;

struct Property {
  std::string name;
  std::string text;            ///< the unevaluated value
  std::optional<Value> value;  ///< once evaluated (properties are evaluated lazily)
  const SourceFile* file = nullptr;
  int line = 0;
  Scope* owner = nullptr;  ///< the scope the value is evaluated in
};

/// What insert_block inserts: expanded output (file null) or unexpanded source.
struct Block {
  const XMLElement* element = nullptr;
  const SourceFile* file = nullptr;
};

struct MacroParam {
  std::string name;
  int stars = 0;         ///< 1: *block, 2: **block
  bool forward = false;  ///< ^ : take the value from the outer scope when it has one
  bool has_default = false;
  std::string default_text;
};

struct Macro {
  std::string name;
  std::vector<MacroParam> params;
  const XMLElement* element = nullptr;
  const SourceFile* file = nullptr;
  Scope* scope = nullptr;  ///< where it was defined
};

/// Names visible at one point. Macro bodies see their parameters, then their caller's names
/// (xacro's dynamic scoping), then the names where the macro was defined.
struct Scope {
  Scope* parent = nullptr;
  Scope* lexical = nullptr;
  std::map<std::string, Property> properties;
  std::map<std::string, Block> blocks;
  std::map<std::string, std::shared_ptr<const Macro>> macros;
  std::map<std::string, std::unique_ptr<Scope>> namespaces;  ///< include ns="..."
};

/// The first scope along the dynamic chain, then along the definition scopes of the running
/// macros, for which `pick` finds something. Each scope is visited once.
template <typename Pick>
auto searchScopes(Scope* scope, const Pick& pick) -> decltype(pick(scope)) {
  for (Scope* s = scope; s; s = s->parent)
    if (auto found = pick(s)) return found;
  std::vector<Scope*> seen;
  for (Scope* s = scope; s; s = s->parent) seen.push_back(s);
  for (size_t k = 0; k < seen.size(); ++k) {
    for (Scope* s = seen[k]->lexical; s; s = s->parent) {
      if (std::find(seen.begin(), seen.end(), s) != seen.end()) continue;
      seen.push_back(s);
      if (auto found = pick(s)) return found;
    }
  }
  return {};
}

/// The scope a dotted name "a.b.c" points into (namespaces a and b), and the last part "c".
Scope* namespaceOf(Scope& scope, const std::string& dotted, std::string& last) {
  std::vector<std::string> parts;
  std::stringstream stream(dotted);
  for (std::string part; std::getline(stream, part, '.');) parts.push_back(part);
  if (parts.size() < 2) return nullptr;
  last = parts.back();
  Scope* ns = searchScopes(&scope, [&](Scope* s) -> Scope* {
    const auto it = s->namespaces.find(parts[0]);
    return it == s->namespaces.end() ? nullptr : it->second.get();
  });
  for (size_t k = 1; ns && k + 1 < parts.size(); ++k) {
    const auto it = ns->namespaces.find(parts[k]);
    ns = it == ns->namespaces.end() ? nullptr : it->second.get();
  }
  return ns;
}

/// xacro's macro params syntax: "a b:=1 c:=^ d:=^|2 e:='x y' *origin **content".
std::vector<MacroParam> parseParams(const std::string& text) {
  std::vector<MacroParam> params;
  std::set<std::string> seen;
  size_t i = 0;
  const size_t n = text.size();
  auto skipSpace = [&] {
    while (i < n && isSpace(text[i])) ++i;
  };
  while (true) {
    skipSpace();
    if (i >= n) break;
    const size_t start = i;
    while (i < n && !isSpace(text[i]) && text[i] != ':' && text[i] != '=') ++i;
    std::string name = text.substr(start, i - start);
    MacroParam param;
    while (param.stars < 2 && !name.empty() && name[0] == '*') {
      ++param.stars;
      name.erase(0, 1);
    }
    if (!isIdentifier(name))
      throw ExprError("invalid parameter name '" + text.substr(start, i - start) + "'");
    param.name = name;
    const size_t after_name = i;
    skipSpace();
    if (text.compare(i, 2, ":=") == 0 || (i < n && text[i] == '=')) {
      i += text[i] == ':' ? 2 : 1;
      skipSpace();
      if (i < n && text[i] == '^') {
        param.forward = true;
        ++i;
        if (i < n && text[i] == '|') ++i;
      }
      const size_t value_start = i;
      while (i < n && !isSpace(text[i])) {
        if (text[i] == '\'' || text[i] == '"') {
          const auto close = text.find(text[i], i + 1);
          if (close == std::string::npos)
            throw ExprError("unterminated quote in the default of '" + name + "'");
          i = close + 1;
        } else {
          ++i;
        }
      }
      param.default_text = text.substr(value_start, i - value_start);
      param.has_default = !param.default_text.empty();
    } else {
      i = after_name;
    }
    if (param.stars > 0 && (param.has_default || param.forward))
      throw ExprError("block parameter '" + std::string(param.stars, '*') + name +
                      "' cannot have a default");
    if (!seen.insert(name).second) throw ExprError("duplicate parameter '" + name + "'");
    params.push_back(std::move(param));
  }
  return params;
}

std::string describeXmlError(const tinyxml2::XMLDocument& doc) {
  switch (doc.ErrorID()) {
    case tinyxml2::XML_ERROR_EMPTY_DOCUMENT:
      return "empty document";
    case tinyxml2::XML_ERROR_MISMATCHED_ELEMENT: {
      // ErrorStr() ends in "XMLElement name=<name>", the element left unclosed.
      const std::string detail = doc.ErrorStr();
      const auto name = detail.rfind("name=");
      if (name == std::string::npos) return "mismatched closing tag";
      return "<" + detail.substr(name + 5) + "> has a mismatched closing tag";
    }
    case tinyxml2::XML_ERROR_PARSING_ELEMENT:
      return "malformed element";
    case tinyxml2::XML_ERROR_PARSING_ATTRIBUTE:
      return "malformed attribute";
    case tinyxml2::XML_ERROR_PARSING_TEXT:
      return "malformed text";
    case tinyxml2::XML_ERROR_PARSING_COMMENT:
      return "malformed comment";
    case tinyxml2::XML_ERROR_PARSING_CDATA:
      return "malformed CDATA section";
    case tinyxml2::XML_ERROR_PARSING_DECLARATION:
      return "malformed declaration";
    default:
      return doc.ErrorName();
  }
}

class Expander {
 public:
  Expander(const PackageResolver& resolver, const XacroSettings& settings)
      : m_resolver(resolver), m_args(settings.args) {}

  std::string run(const fs::path& file);

 private:
  /// Where a piece of text stands, for error messages.
  struct Where {
    const SourceFile* file = nullptr;
    int line = 0;
    std::string element;
    std::string attribute;
  };
  struct Frame {
    std::string macro;
    const SourceFile* file = nullptr;
    int line = 0;
  };
  /// Counts nesting of macro calls, includes and block insertions; pops on scope exit.
  class Nesting {
   public:
    Nesting(Expander& expander, const Where& where, const std::string& what)
        : m_expander(expander) {
      if (++m_expander.m_depth > kMaxDepth)
        m_expander.fail(where, what + " nested deeper than " + std::to_string(kMaxDepth) +
                                   " levels (endless recursion?)");
    }
    ~Nesting() { --m_expander.m_depth; }
    Nesting(const Nesting&) = delete;
    Nesting& operator=(const Nesting&) = delete;

   private:
    Expander& m_expander;
  };

  [[noreturn]] void fail(const std::string& file, int line, const std::string& element,
                         std::string problem) const;
  [[noreturn]] void fail(const Where& where, const std::string& problem) const;
  Where at(const XMLElement& element, const SourceFile& file,
           const std::string& attribute = "") const;
  std::string required(const XMLElement& element, const SourceFile& file, const char* name) const;

  const SourceFile& load(const fs::path& path);
  void expandChildren(const XMLNode& parent, const SourceFile& file, Scope& scope, XMLNode& out);
  void expandElement(const XMLElement& element, const SourceFile& file, Scope& scope, XMLNode& out);
  void expandXacro(const XMLElement& element, const std::string& prefix, const std::string& local,
                   const SourceFile& file, Scope& scope, XMLNode& out);
  void copyAttributes(const XMLElement& element, const SourceFile& file, Scope& scope,
                      XMLElement& copy, const std::string& skip);
  void defineProperty(const XMLElement& element, const SourceFile& file, Scope& scope);
  void defineMacro(const XMLElement& element, const SourceFile& file, Scope& scope);
  void callMacro(const XMLElement& element, const std::string& name, const SourceFile& file,
                 Scope& scope, XMLNode& out, const std::string& skip);
  void include(const XMLElement& element, const SourceFile& file, Scope& scope, XMLNode& out);
  void insertBlock(const XMLElement& element, const SourceFile& file, Scope& scope, XMLNode& out);

  Value evalText(const std::string& text, const Where& where, Scope& scope);
  std::string evalString(const std::string& text, const Where& where, Scope& scope) {
    return toText(evalText(text, where, scope));
  }
  Value evalExpression(const std::string& expr, const Where& where, Scope& scope);
  std::string substitute(const std::string& inner, const Where& where, Scope& scope);
  std::optional<Value> lookupProperty(const std::string& name, Scope& scope);
  const Value& resolve(Property& property);
  const Macro* findMacro(const std::string& name, Scope& scope);
  std::string findPackage(const std::string& package, const Where& where) const;

  const PackageResolver& m_resolver;
  std::map<std::string, std::string> m_args;
  std::map<std::string, std::unique_ptr<SourceFile>> m_files;
  tinyxml2::XMLDocument m_out;
  std::vector<Frame> m_frames;           ///< macro calls being expanded, outermost first
  std::vector<std::string> m_resolving;  ///< properties being evaluated (cycle detection)
  int m_depth = 0;
};

void Expander::fail(const std::string& file, int line, const std::string& element,
                    std::string problem) const {
  for (size_t k = 0; k < std::min(m_frames.size(), kShownFrames); ++k) {
    const Frame& frame = m_frames[m_frames.size() - 1 - k];
    problem += k == 0 ? " (in macro '" : ", in macro '";
    problem +=
        frame.macro + "' called at " + frame.file->path.string() + ":" + std::to_string(frame.line);
  }
  if (m_frames.size() > kShownFrames) problem += ", ...";
  if (!m_frames.empty()) problem += ")";
  throw LoadError(file, line, element, problem);
}

void Expander::fail(const Where& where, const std::string& problem) const {
  fail(where.file ? where.file->path.string() : std::string(), where.line, where.element,
       where.attribute.empty() ? problem : "attribute '" + where.attribute + "': " + problem);
}

Expander::Where Expander::at(const XMLElement& element, const SourceFile& file,
                             const std::string& attribute) const {
  return Where{&file, element.GetLineNum(), element.Name(), attribute};
}

std::string Expander::required(const XMLElement& element, const SourceFile& file,
                               const char* name) const {
  const char* value = element.Attribute(name);
  if (!value) fail(at(element, file), std::string("missing attribute '") + name + "'");
  return value;
}

const SourceFile& Expander::load(const fs::path& path) {
  auto& slot = m_files[path.string()];
  if (slot) return *slot;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw LoadError(path.string(), 0, "", "cannot read file");
  std::stringstream text;
  text << in.rdbuf();
  const std::string xml = text.str();
  auto source = std::make_unique<SourceFile>();
  source->path = path;
  if (source->doc.Parse(xml.data(), xml.size()) != tinyxml2::XML_SUCCESS) {
    const std::string problem = "XML syntax error: " + describeXmlError(source->doc);
    const int line = source->doc.ErrorLineNum();
    m_files.erase(path.string());
    fail(path.string(), line, "", problem);
  }
  slot = std::move(source);
  return *slot;
}

std::string Expander::run(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw LoadError(file.string(), 0, "", "cannot open file");
  const SourceFile& top = load(file);
  Scope global;
  m_out.InsertEndChild(m_out.NewDeclaration());
  expandChildren(top.doc, top, global, m_out);
  int roots = 0;
  for (const XMLElement* e = m_out.FirstChildElement(); e; e = e->NextSiblingElement()) ++roots;
  if (roots != 1) {
    const XMLElement* root = top.doc.RootElement();
    fail(top.path.string(), root ? root->GetLineNum() : 0, root ? root->Name() : "",
         "the expanded document has " + std::to_string(roots) +
             " top-level elements; it needs exactly one");
  }
  tinyxml2::XMLPrinter printer;
  m_out.Print(&printer);
  return printer.CStr();
}

void Expander::expandChildren(const XMLNode& parent, const SourceFile& file, Scope& scope,
                              XMLNode& out) {
  const XMLElement* parent_element = parent.ToElement();
  const std::string parent_name = parent_element ? parent_element->Name() : "";
  for (const XMLNode* child = parent.FirstChild(); child; child = child->NextSibling()) {
    if (const XMLElement* element = child->ToElement()) {
      expandElement(*element, file, scope, out);
    } else if (const tinyxml2::XMLText* text = child->ToText()) {
      if (text->CData()) {
        tinyxml2::XMLText* copy = m_out.NewText(text->Value());
        copy->SetCData(true);
        out.InsertEndChild(copy);
        continue;
      }
      const Where where{&file, text->GetLineNum(), parent_name, ""};
      const std::string value = evalString(text->Value(), where, scope);
      if (!value.empty()) out.InsertEndChild(m_out.NewText(value.c_str()));
    } else if (const tinyxml2::XMLComment* comment = child->ToComment()) {
      out.InsertEndChild(m_out.NewComment(comment->Value()));
    }
  }
}

void Expander::expandElement(const XMLElement& element, const SourceFile& file, Scope& scope,
                             XMLNode& out) {
  const std::string_view qualified = element.Name();
  if (auto prefix = xacroPrefix(element, qualified)) {
    expandXacro(element, *prefix, std::string(qualified.substr(prefix->size() + 1)), file, scope,
                out);
    return;
  }
  XMLElement* copy = m_out.NewElement(element.Name());
  out.InsertEndChild(copy);
  copyAttributes(element, file, scope, *copy, "");
  expandChildren(element, file, scope, *copy);
}

void Expander::copyAttributes(const XMLElement& element, const SourceFile& file, Scope& scope,
                              XMLElement& copy, const std::string& skip) {
  for (const XMLAttribute* a = element.FirstAttribute(); a; a = a->Next()) {
    const std::string name = a->Name();
    if (name == skip) continue;
    if (name.rfind("xmlns:", 0) == 0 && isXacroUri(a->Value())) continue;
    const Where where{&file, a->GetLineNum(), element.Name(), name};
    if (xacroPrefix(element, name)) fail(where, "unsupported xacro attribute");
    copy.SetAttribute(name.c_str(), evalString(a->Value(), where, scope).c_str());
  }
}

void Expander::expandXacro(const XMLElement& element, const std::string& prefix,
                           const std::string& local, const SourceFile& file, Scope& scope,
                           XMLNode& out) {
  if (local == "property") {
    defineProperty(element, file, scope);
  } else if (local == "macro") {
    defineMacro(element, file, scope);
  } else if (local == "include") {
    include(element, file, scope, out);
  } else if (local == "if" || local == "unless") {
    const std::string text = required(element, file, "value");
    const Where where = at(element, file, "value");
    const Value value = evalText(text, where, scope);
    const auto condition = toCondition(value);
    if (!condition)
      fail(where, "'" + text + "' evaluated to '" + toText(value) + "', which is not a boolean");
    if (*condition == (local == "if")) expandChildren(element, file, scope, out);
  } else if (local == "arg") {
    const std::string name = required(element, file, "name");
    if (const char* default_value = element.Attribute("default")) {
      const std::string value = evalString(default_value, at(element, file, "default"), scope);
      m_args.emplace(name, value);  // a value from the settings wins
    }
  } else if (local == "insert_block") {
    insertBlock(element, file, scope, out);
  } else if (local == "element") {
    const std::string name_attribute = prefix + ":name";
    const std::string name = evalString(required(element, file, name_attribute.c_str()),
                                        at(element, file, name_attribute), scope);
    if (name.empty()) fail(at(element, file, name_attribute), "empty element name");
    XMLElement* copy = m_out.NewElement(name.c_str());
    out.InsertEndChild(copy);
    copyAttributes(element, file, scope, *copy, name_attribute);
    expandChildren(element, file, scope, *copy);
  } else if (local == "attribute") {
    XMLElement* parent = out.ToElement();
    if (!parent) fail(at(element, file), "needs a parent element");
    const std::string name =
        evalString(required(element, file, "name"), at(element, file, "name"), scope);
    const std::string value =
        evalString(required(element, file, "value"), at(element, file, "value"), scope);
    if (name.empty()) fail(at(element, file, "name"), "empty attribute name");
    parent->SetAttribute(name.c_str(), value.c_str());
  } else if (local == "call") {
    const std::string name =
        evalString(required(element, file, "macro"), at(element, file, "macro"), scope);
    callMacro(element, name, file, scope, out, "macro");
  } else {
    callMacro(element, local, file, scope, out, "");
  }
}

void Expander::defineProperty(const XMLElement& element, const SourceFile& file, Scope& scope) {
  const std::string name = required(element, file, "name");
  if (!isIdentifier(name)) fail(at(element, file, "name"), "invalid property name '" + name + "'");
  Scope* target = &scope;
  const std::string scope_name = element.Attribute("scope") ? element.Attribute("scope") : "";
  if (scope_name == "parent") {
    if (scope.parent) target = scope.parent;
  } else if (scope_name == "global") {
    while (target->parent) target = target->parent;
  } else if (!scope_name.empty() && scope_name != "local") {
    fail(at(element, file, "scope"), "unknown scope '" + scope_name + "'");
  }
  if (element.BoolAttribute("remove", false)) {
    target->properties.erase(name);
    target->blocks.erase("**" + name);
    return;
  }
  const char* value = element.Attribute("value");
  const char* default_value = element.Attribute("default");
  if (!value && !default_value) {
    target->blocks["**" + name] = Block{&element, &file};
    return;
  }
  if (!value && lookupProperty(name, scope)) return;  // default= only when still undefined
  Property property{name,  value ? value : default_value, std::nullopt,
                    &file, element.GetLineNum(),          target};
  const bool lazy = target == &scope && !element.Attribute("lazy_eval", "false");
  if (!lazy)
    property.value =
        literal(evalText(property.text, at(element, file, value ? "value" : "default"), scope));
  target->properties.insert_or_assign(name, std::move(property));
}

void Expander::defineMacro(const XMLElement& element, const SourceFile& file, Scope& scope) {
  const std::string name = required(element, file, "name");
  if (!isIdentifier(name)) fail(at(element, file, "name"), "invalid macro name '" + name + "'");
  auto macro = std::make_shared<Macro>();
  macro->name = name;
  try {
    macro->params = parseParams(element.Attribute("params") ? element.Attribute("params") : "");
  } catch (const ExprError& error) {
    fail(at(element, file, "params"), error.what());
  }
  macro->element = &element;
  macro->file = &file;
  macro->scope = &scope;
  scope.macros[name] = std::move(macro);
}

const Macro* Expander::findMacro(const std::string& name, Scope& scope) {
  if (name.find('.') == std::string::npos)
    return searchScopes(&scope, [&](Scope* s) -> const Macro* {
      const auto it = s->macros.find(name);
      return it == s->macros.end() ? nullptr : it->second.get();
    });
  std::string last;
  Scope* ns = namespaceOf(scope, name, last);
  if (!ns) return nullptr;
  const auto it = ns->macros.find(last);
  return it == ns->macros.end() ? nullptr : it->second.get();
}

void Expander::callMacro(const XMLElement& element, const std::string& name, const SourceFile& file,
                         Scope& scope, XMLNode& out, const std::string& skip) {
  const Where where = at(element, file);
  const Macro* macro = findMacro(name, scope);
  if (!macro) fail(where, "unknown macro '" + name + "'");
  const Nesting nesting(*this, where, "macro '" + name + "'");

  Scope call;
  call.parent = &scope;
  call.lexical = macro->scope;
  std::set<std::string> given;
  for (const XMLAttribute* a = element.FirstAttribute(); a; a = a->Next()) {
    const std::string param = a->Name();
    if (param == skip || param.rfind("xmlns:", 0) == 0) continue;
    const Where attribute_where{&file, a->GetLineNum(), element.Name(), param};
    const bool known = std::any_of(macro->params.begin(), macro->params.end(),
                                   [&](const auto& p) { return p.stars == 0 && p.name == param; });
    if (!known) fail(attribute_where, "macro '" + name + "' has no parameter '" + param + "'");
    const Value value = literal(evalText(a->Value(), attribute_where, scope));
    call.properties.insert_or_assign(param,
                                     Property{param, "", value, &file, a->GetLineNum(), &call});
    given.insert(param);
  }

  // Block arguments are the call's child elements, expanded in the caller's scope.
  XMLElement* blocks = m_out.NewElement("xacro-blocks");  // never linked; freed with m_out
  expandChildren(element, file, scope, *blocks);
  const XMLElement* next = blocks->FirstChildElement();
  for (const MacroParam& param : macro->params) {
    if (param.stars == 0) continue;
    const std::string key = std::string(static_cast<size_t>(param.stars), '*') + param.name;
    if (!next) fail(where, "macro '" + name + "' needs a block for parameter '" + key + "'");
    call.blocks[key] = Block{next, nullptr};
    next = next->NextSiblingElement();
  }
  if (next)
    fail(where, "macro '" + name + "' got an unused block <" + std::string(next->Name()) + ">");

  std::vector<std::string> missing;
  for (const MacroParam& param : macro->params) {
    if (param.stars != 0 || given.count(param.name)) continue;
    std::optional<Value> value;
    if (param.forward) value = lookupProperty(param.name, scope);
    if (!value && param.has_default)
      value =
          literal(evalText(param.default_text, at(*macro->element, *macro->file, "params"), scope));
    if (!value && param.forward)
      fail(where, "macro '" + name + "' forwards parameter '" + param.name +
                      "' (^) from the outer scope, but no property '" + param.name +
                      "' is defined there");
    if (!value) {
      missing.push_back("'" + param.name + "'");
      continue;
    }
    call.properties.insert_or_assign(
        param.name, Property{param.name, "", *value, &file, element.GetLineNum(), &call});
  }
  if (!missing.empty()) {
    std::string list;
    for (const auto& m : missing) list += (list.empty() ? "" : ", ") + m;
    fail(where,
         "macro '" + name + "' is missing parameter" + (missing.size() > 1 ? "s " : " ") + list);
  }

  m_frames.push_back({name, &file, element.GetLineNum()});
  expandChildren(*macro->element, *macro->file, call, out);
  m_frames.pop_back();
}

void Expander::include(const XMLElement& element, const SourceFile& file, Scope& scope,
                       XMLNode& out) {
  const Where where = at(element, file, "filename");
  const std::string filename = evalString(required(element, file, "filename"), where, scope);
  fs::path path = filename;
  if (path.is_relative()) path = file.path.parent_path() / path;
  path = path.lexically_normal();
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) fail(where, "included file not found: " + path.string());
  const Nesting nesting(*this, at(element, file), "include of " + path.string());
  const SourceFile& included = load(path);
  Scope* target = &scope;
  if (const char* ns_text = element.Attribute("ns")) {
    const std::string ns = evalString(ns_text, at(element, file, "ns"), scope);
    if (!isIdentifier(ns)) fail(at(element, file, "ns"), "invalid namespace '" + ns + "'");
    auto& slot = scope.namespaces[ns];
    if (!slot) {
      slot = std::make_unique<Scope>();
      slot->parent = &scope;
    }
    target = slot.get();
  }
  // The included file's root element (normally <robot>) is dropped; its children splice in.
  if (const XMLElement* root = included.doc.RootElement())
    expandChildren(*root, included, *target, out);
}

void Expander::insertBlock(const XMLElement& element, const SourceFile& file, Scope& scope,
                           XMLNode& out) {
  const std::string name =
      evalString(required(element, file, "name"), at(element, file, "name"), scope);
  auto find = [&](const std::string& key) {
    return searchScopes(&scope, [&](Scope* s) -> const Block* {
      const auto it = s->blocks.find(key);
      return it == s->blocks.end() ? nullptr : &it->second;
    });
  };
  const Block* block = find("**" + name);
  const bool content_only = block != nullptr;
  if (!block) block = find("*" + name);
  if (!block) fail(at(element, file, "name"), "undefined block '" + name + "'");
  if (block->file) {
    // A property block: expanded here, in the scope of the insertion.
    const Nesting nesting(*this, at(element, file), "block '" + name + "'");
    expandChildren(*block->element, *block->file, scope, out);
    return;
  }
  if (!content_only) {
    out.InsertEndChild(block->element->DeepClone(&m_out));
    return;
  }
  for (const XMLNode* child = block->element->FirstChild(); child; child = child->NextSibling())
    out.InsertEndChild(child->DeepClone(&m_out));
}

Value Expander::evalText(const std::string& text, const Where& where, Scope& scope) {
  std::vector<Value> parts;
  std::string pending;  // literal text not yet in parts
  auto flush = [&] {
    if (!pending.empty()) parts.emplace_back(std::move(pending));
    pending.clear();
  };
  const size_t n = text.size();
  size_t i = 0;
  while (i < n) {
    const size_t dollar = text.find('$', i);
    if (dollar == std::string::npos) {
      pending += text.substr(i);
      break;
    }
    pending += text.substr(i, dollar - i);
    size_t j = dollar;
    while (j < n && text[j] == '$') ++j;
    const bool brace = j < n && (text[j] == '{' || text[j] == '(');
    if (brace && j - dollar >= 2) {
      pending += text.substr(dollar + 1, j - dollar);  // "$${" is a literal "${"
      i = j + 1;
    } else if (brace && text[j] == '{') {
      const size_t close = text.find('}', j);
      if (close == std::string::npos) fail(where, "unterminated '${' in '" + text + "'");
      flush();
      parts.push_back(evalExpression(text.substr(j + 1, close - j - 1), where, scope));
      i = close + 1;
    } else if (brace) {
      const size_t close = closingParen(text, j);
      if (close == std::string::npos) fail(where, "unterminated '$(' in '" + text + "'");
      flush();
      parts.emplace_back(substitute(text.substr(j + 1, close - j - 1), where, scope));
      i = close + 1;
    } else {
      pending += text.substr(dollar, j - dollar);
      i = j;
    }
  }
  flush();
  if (parts.empty()) return std::string();
  if (parts.size() == 1) return parts.front();  // a lone ${...} keeps its type
  std::string joined;
  for (const auto& part : parts) joined += toText(part);
  return joined;
}

Value Expander::evalExpression(const std::string& expr, const Where& where, Scope& scope) {
  // $(...) inside ${...} is replaced textually first, as xacro does.
  std::string source;
  for (size_t i = 0; i < expr.size();) {
    if (expr.compare(i, 2, "$(") == 0) {
      const size_t close = closingParen(expr, i + 1);
      if (close == std::string::npos) fail(where, "unterminated '$(' in '${" + expr + "}'");
      source += substitute(expr.substr(i + 2, close - i - 2), where, scope);
      i = close + 1;
    } else {
      source += expr[i++];
    }
  }
  try {
    return evaluate(source, [&](const std::string& name) { return lookupProperty(name, scope); });
  } catch (const ExprError& error) {
    fail(where, "in '${" + expr + "}': " + error.what());
  }
}

std::string Expander::findPackage(const std::string& package, const Where& where) const {
  if (auto dir = m_resolver.findPackage(package)) {
    fs::path normal = dir->lexically_normal();
    if (!normal.has_filename() && normal.has_parent_path()) normal = normal.parent_path();
    return normal.string();
  }
  std::string searched;
  for (const auto& root : m_resolver.searchRoots()) searched += " " + root.string();
  if (searched.empty()) searched = " (nothing; give a package path or set ROS_PACKAGE_PATH)";
  fail(where, "package '" + package + "' not found; searched:" + searched);
}

std::string Expander::substitute(const std::string& inner, const Where& where, Scope& scope) {
  const Nesting nesting(*this, where, "$(...) substitutions");
  const std::string command_text = evalString(inner, where, scope);
  const std::string trimmed(trim(command_text));
  const size_t space = std::min(trimmed.find_first_of(" \t\r\n"), trimmed.size());
  const std::string command = trimmed.substr(0, space);
  const std::string rest(trim(std::string_view(trimmed).substr(space)));
  const std::string quoted = "$(" + command_text + ")";
  auto single = [&](const char* what) {
    if (rest.empty() || std::any_of(rest.begin(), rest.end(), isSpace))
      fail(where, quoted + ": needs one " + what);
  };
  if (command == "find") {
    single("package name");
    return findPackage(rest, where);
  }
  if (command == "arg") {
    single("argument name");
    const auto it = m_args.find(rest);
    if (it == m_args.end())
      fail(where, quoted + ": undefined argument '" + rest + "' (declare it with xacro:arg)");
    return it->second;
  }
  if (command == "env" || command == "optenv") {
    if (rest.empty()) fail(where, quoted + ": needs a variable name");
    const size_t name_end = std::min(rest.find_first_of(" \t\r\n"), rest.size());
    const std::string name = rest.substr(0, name_end);
    if (const char* value = std::getenv(name.c_str())) return value;
    if (command == "optenv") return std::string(trim(std::string_view(rest).substr(name_end)));
    if (name_end != rest.size()) fail(where, quoted + ": needs one variable name");
    fail(where, quoted + ": environment variable '" + name + "' is not set");
  }
  if (command == "dirname") {
    std::error_code ec;
    return fs::absolute(where.file->path, ec).lexically_normal().parent_path().string();
  }
  if (command == "cwd") {
    std::error_code ec;
    return fs::current_path(ec).string();
  }
  if (command == "eval") {
    // roslaunch's $(eval): names are the args (as strings); arg() and find() are functions.
    auto lookup = [&](const std::string& name) -> std::optional<Value> {
      const auto it = m_args.find(name);
      if (it == m_args.end()) return std::nullopt;
      return Value(it->second);
    };
    auto hook = [&](const std::string& name,
                    const std::vector<Value>& args) -> std::optional<Value> {
      if (name != "arg" && name != "find") return std::nullopt;
      if (args.size() != 1 || !std::holds_alternative<std::string>(args[0]))
        throw ExprError(name + "() takes one string");
      const std::string& key = std::get<std::string>(args[0]);
      if (name == "find") return Value(findPackage(key, where));
      const auto it = m_args.find(key);
      if (it == m_args.end()) throw ExprError("undefined argument '" + key + "'");
      return Value(it->second);
    };
    try {
      return toText(evaluate(rest, lookup, hook));
    } catch (const ExprError& error) {
      fail(where, "in '" + quoted + "': " + error.what());
    }
  }
  fail(where, "unsupported substitution '" + quoted + "'");
}

std::optional<Value> Expander::lookupProperty(const std::string& name, Scope& scope) {
  Property* property = nullptr;
  if (name.find('.') == std::string::npos) {
    property = searchScopes(&scope, [&](Scope* s) -> Property* {
      const auto it = s->properties.find(name);
      return it == s->properties.end() ? nullptr : &it->second;
    });
  } else {
    std::string last;
    if (Scope* ns = namespaceOf(scope, name, last)) {
      const auto it = ns->properties.find(last);
      if (it != ns->properties.end()) property = &it->second;
    }
  }
  if (!property) return std::nullopt;
  return resolve(*property);
}

const Value& Expander::resolve(Property& property) {
  if (property.value) return *property.value;
  const Where where{property.file, property.line, "xacro:property", "value"};
  const auto cycle = std::find(m_resolving.begin(), m_resolving.end(), property.name);
  if (cycle != m_resolving.end()) {
    std::string chain;
    for (auto it = cycle; it != m_resolving.end(); ++it) chain += *it + " -> ";
    fail(where, "circular property definition: " + chain + property.name);
  }
  m_resolving.push_back(property.name);
  Value value = literal(evalText(property.text, where, *property.owner));
  m_resolving.pop_back();
  property.value = std::move(value);
  return *property.value;
}

}  // namespace

std::string expandXacro(const std::filesystem::path& file, const PackageResolver& resolver,
                        const XacroSettings& settings) {
  Expander expander(resolver, settings);
  return expander.run(file);
}

}  // namespace hg
