// CSV_WRITER_n (4diac's util library): INIT opens FILE_NAME (QI = TRUE) or closes it
// (QI = FALSE); REQ appends one line with SD_1..SD_n, separated by "; ".
#include <fstream>
#include <memory>
#include <vector>

#include "jointblocks/runtime/basic_block.hpp"
#include "jointblocks/runtime/type_registry.hpp"

namespace jb::rt {
namespace {

class CsvWriter final : public BasicBlock {
 public:
  In<bool> QI{*this, "QI"};
  In<std::string> FILE_NAME{*this, "FILE_NAME"};
  Out<bool> QO{*this, "QO"};
  Out<std::string> STATUS{*this, "STATUS"};
  explicit CsvWriter(int n) {
    for (int i = 1; i <= n; ++i)
      sd_.push_back(
          std::make_unique<AnyIn>(*this, "SD_" + std::to_string(i), *find_builtin_type("ANY")));
    INIT = std::make_unique<EventIn>(*this, "INIT", std::vector<const InPort*>{&QI, &FILE_NAME});
    REQ = std::make_unique<EventIn>(*this, "REQ", with());
    INITO = std::make_unique<EventOut>(*this, "INITO", std::vector<const OutPort*>{&QO, &STATUS});
    CNF = std::make_unique<EventOut>(*this, "CNF", std::vector<const OutPort*>{&QO, &STATUS});
  }
  std::unique_ptr<EventIn> INIT, REQ;
  std::unique_ptr<EventOut> INITO, CNF;

 private:
  std::vector<const InPort*> with() const {
    std::vector<const InPort*> w = {&QI};
    for (const auto& p : sd_) w.push_back(p.get());
    return w;
  }
  void on(const EventIn& e) override {
    if (&e == INIT.get()) {
      if (*QI) {
        if (file_.is_open()) {
          QO = false;
          STATUS = "file already open";
        } else {
          file_.open(*FILE_NAME, std::ios::out | std::ios::trunc);
          QO = file_.is_open();
          STATUS = *QO ? "OK" : "cannot open " + *FILE_NAME;
        }
      } else {
        if (file_.is_open()) file_.close();
        QO = false;
        STATUS = "closed";
      }
      (*INITO)();
      return;
    }
    if (!*QI || !file_.is_open()) {
      QO = false;
      STATUS = file_.is_open() ? "QI is FALSE" : "file not open";
      (*CNF)();
      return;
    }
    for (std::size_t i = 0; i < sd_.size(); ++i) {
      if (i) file_ << "; ";
      file_ << sd_[i]->value().to_string();
    }
    file_ << '\n';
    file_.flush();
    QO = static_cast<bool>(file_);
    STATUS = *QO ? "OK" : "write failed";
    (*CNF)();
  }
  void on_stop() override {
    if (file_.is_open()) file_.close();
  }

  std::vector<std::unique_ptr<AnyIn>> sd_;
  std::ofstream file_;
};

}  // namespace

void register_csv_writer(TypeRegistry& r) {
  r.add_generic(
      "CSV_WRITER", 1,
      [](std::span<const int> n) { return std::unique_ptr<Block>(new CsvWriter(n[0])); },
      "CSV_WRITER_n: one line of SD_1..SD_n per REQ into FILE_NAME");
}

}  // namespace jb::rt
