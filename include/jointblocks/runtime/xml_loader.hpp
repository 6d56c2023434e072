// IEC 61499-2 XML as the Eclipse 4diac IDE writes it: type files (.fbt, .adp, .dtp) and system
// files (.sys). Both generations of IDE files are accepted; attributes and elements the runtime
// has no use for (x, y, Comment, Attribute, VersionInfo, Identification, ECC, algorithms,
// Segment, Link) are ignored. Every error names the file, the line and the element.
#pragma once

#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "jointblocks/common/result.hpp"
#include "jointblocks/runtime/network.hpp"
#include "jointblocks/st/fb_body.hpp"

namespace jb::rt {

/// What a type file declares.
struct TypeFile {
  enum class Kind : std::uint8_t { Composite, Basic, Simple, Service, Adapter, Data, SubApp };
  Kind kind = Kind::Basic;
  std::string name;
  BlockInterface interface;                  ///< blocks and adapters
  std::shared_ptr<CompositeType> composite;  ///< Kind::Composite
  std::shared_ptr<AdapterType> adapter;      ///< Kind::Adapter
  std::shared_ptr<DataType> data_type;       ///< Kind::Data
  std::shared_ptr<const st::FbBody> body;    ///< Kind::Basic, Kind::Simple
  /// The array types its ports and fields use (ArraySize): the TypeFile's, or the library's once
  /// a TypeLoader has loaded it.
  std::vector<std::shared_ptr<const DataType>> arrays;
  SourceLocation where;
};

/// Parses one .fbt / .adp / .dtp file; data types it names are looked up in `types`.
Result<TypeFile> load_type_file(const std::filesystem::path& path, const TypeLibrary& types);

/// Finds type files on a search path: `NAME.fbt` / `.adp` / `.dtp` in the directories (and
/// their subdirectories), loading composites, adapters and data types into `types` on demand.
class TypeLoader {
 public:
  explicit TypeLoader(std::vector<std::filesystem::path> search_path);
  /// A basic or simple FB's file found on the path wins over a C++ type of its name.
  void prefer_files(bool prefer) { prefer_files_ = prefer; }
  /// Makes sure every type `spec` (and, recursively, the composites it uses) needs is known:
  /// a C++ type, or a composite/adapter found on the path. Errors name the block and file.
  Result<bool> resolve(const NetworkSpec& spec, TypeLibrary& types);
  Result<bool> resolve_adapter(const std::string& name, const SourceLocation& where,
                               TypeLibrary& types);
  Result<bool> resolve_data_type(const std::string& name, const SourceLocation& where,
                                 TypeLibrary& types);
  /// Parses a type file, finding the data types it names on the path.
  Result<TypeFile> load_file(const std::filesystem::path& file, TypeLibrary& types);
  /// A basic or simple FB's type, from its loaded file, run by the Structured Text engine: its
  /// plugs' and sockets' adapter types found on the path, and checked (st::check_type).
  Result<std::shared_ptr<const st::StType>> st_type(const TypeFile& tf,
                                                    const std::filesystem::path& file,
                                                    TypeLibrary& types);

 private:
  std::filesystem::path find(const std::string& name, const char* extension) const;
  Result<bool> resolve_block(const BlockSpec& block, TypeLibrary& types);
  /// A built-in library function behind an interface-only file of its name; false: none.
  Result<bool> library_function_behind_file(const BlockSpec& block, TypeLibrary& types);
  std::vector<std::filesystem::path> search_path_;
  bool prefer_files_ = false;
  std::vector<std::string> composite_stack_;  ///< composites whose bodies are being resolved
  std::set<std::string> resolved_;            ///< composites whose bodies are resolved
  std::vector<std::string> data_stack_;       ///< data types being loaded
  std::map<std::string, std::filesystem::path> index_;  ///< lower-case file name -> path
};

struct ResourceSpec {
  std::string name;
  std::string type;
  NetworkSpec network;  ///< the resource's own FBNetwork: local blocks and connections
  std::vector<ParameterSpec> parameters;
  SourceLocation where;
};

struct DeviceSpec {
  std::string name;
  std::string type;
  std::vector<ResourceSpec> resources;
  std::vector<ParameterSpec> parameters;
  SourceLocation where;
};

struct ApplicationSpec {
  std::string name;
  NetworkSpec network;
  SourceLocation where;
};

struct MappingSpec {
  std::string from;  ///< "App.FB" (or "App.SubApp.FB")
  std::string to;    ///< "Device.Resource.FB"
  SourceLocation where;
};

struct SystemSpec {
  std::string name;
  std::filesystem::path file;
  std::vector<ApplicationSpec> applications;
  std::vector<DeviceSpec> devices;
  std::vector<MappingSpec> mappings;
  /// SubApps of the applications, as composite types named "App.SubAppPath" (flattened on build).
  std::map<std::string, std::shared_ptr<CompositeType>> subapps;
  /// The array types the subapplications' interfaces use (ArraySize).
  std::vector<std::shared_ptr<const DataType>> arrays;
  /// The data types of .dtp files beside the system that those interfaces name (OPCUATests'
  /// LocalizedText), loaded as the file is read; the system's library takes them.
  TypeLibrary data_types;
};

/// Parses a .sys file (structure only; types are resolved when it is built).
Result<SystemSpec> load_system_file(const std::filesystem::path& path, const TypeLibrary& types);
/// The same from text; `name` stands for the file in messages.
Result<SystemSpec> parse_system(std::string_view xml, const std::filesystem::path& name,
                                const TypeLibrary& types);
/// A type file from text.
Result<TypeFile> parse_type_file(std::string_view xml, const std::string& name,
                                 const TypeLibrary& types);

/// A FORTE boot file (.fboot): one device's management commands, one per line,
/// `Resource;<Request ID=".." Action="CREATE|WRITE|START">...</Request>` (an empty resource names
/// the device). CREATE FB makes a resource (device level) or a block; WRITE Connection sets a
/// parameter; CREATE Connection connects (event or data, from the source port); START starts.
/// A resource of type EMB_RES holds a START block (E_RESTART), as in FORTE. The device is named
/// after the file.
Result<SystemSpec> load_boot_file(const std::filesystem::path& path);

/// One device of `sys` as a FORTE boot file's text: the requests the 4diac IDE sends when it
/// deploys it (`jb boot`). Subapplications are flattened (blocks `Sub.FB`, pins joined, pin values
/// written to the inputs they reach); a connection to another device or resource is not deployed
/// (a warning names it), as the IDE does not deploy one.
/// `resources` (empty: all) selects resources, as the IDE deploys the ones selected.
Result<std::string> boot_file_text(const SystemSpec& sys, const std::string& device,
                                   const std::set<std::string>& resources = {});

/// The 4diac IDE's virtual DNS (virtualDNS.dns): the entries of its active collection.
Result<std::map<std::string, std::string>> load_virtual_dns(const std::filesystem::path& path);
/// Replaces every %NAME% in parameter values; an unknown name is an error naming the parameter.
Result<bool> substitute_dns(NetworkSpec& spec, const std::map<std::string, std::string>& dns);

/// The one network a system runs: every selected application's blocks under "App.FB", every
/// resource's own blocks under "Device.Resource.FB", each mapped to its "Device.Resource".
/// `application` (empty: all) and `device` (empty: all) select what runs.
Result<NetworkSpec> system_network(const SystemSpec& sys, const std::string& application,
                                   const std::string& device);

}  // namespace jb::rt
