#include "parser.hpp"

namespace jb::rt::xml {

Result<const XMLElement*> open(tinyxml2::XMLDocument& doc, const fs::path& path) {
  const tinyxml2::XMLError e = doc.LoadFile(path.string().c_str());
  if (e == tinyxml2::XML_ERROR_FILE_NOT_FOUND ||
      e == tinyxml2::XML_ERROR_FILE_COULD_NOT_BE_OPENED) {
    return Error{path.string() + ": cannot open the file"};
  }
  if (e != tinyxml2::XML_SUCCESS) {
    return Error{path.string() + ":" + std::to_string(doc.ErrorLineNum()) +
                 ": not well-formed XML (" + doc.ErrorStr() + ")"};
  }
  const XMLElement* root = doc.RootElement();
  if (!root) return Error{path.string() + ": empty document"};
  return root;
}

Result<const XMLElement*> open_text(tinyxml2::XMLDocument& doc, std::string_view xml,
                                    const std::string& name) {
  if (doc.Parse(xml.data(), xml.size()) != tinyxml2::XML_SUCCESS) {
    return Error{name + ":" + std::to_string(doc.ErrorLineNum()) + ": not well-formed XML (" +
                 doc.ErrorStr() + ")"};
  }
  const XMLElement* root = doc.RootElement();
  if (!root) return Error{name + ": empty document"};
  return root;
}

DataTypeLookup library_lookup(const TypeLibrary& types) {
  return [&types](const std::string& name, const SourceLocation&, std::string&) {
    return types.find_data_type(name);
  };
}

}  // namespace jb::rt::xml
