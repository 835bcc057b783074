// Fuzz target: the candump log parser (tools/canlog, legd/canlog/log_format.hpp).
// Properties, beyond "no crash, no UB":
//   - read_log either returns records or throws LogParseError (nothing else) whose
//     what() names the line;
//   - every record it accepts is one candump could have written: format_record() takes
//     it, and parsing that line again gives the same record (the writer and the reader
//     agree; the frame passes the transport's validate(), so replaying it is possible).
#include <sstream>
#include <string>

#include "fuzz_support.hpp"
#include "legd/canlog/log_format.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::istringstream in(text);
  std::vector<legd::canlog::LogRecord> records;
  try {
    records = legd::canlog::read_log(in);
  } catch (const legd::canlog::LogParseError& e) {
    LEGD_FUZZ_CHECK(e.line() >= 1 && !e.reason().empty());
    LEGD_FUZZ_CHECK(std::string(e.what()).rfind("line ", 0) == 0);
    return 0;
  }
  for (const legd::canlog::LogRecord& r : records) {
    LEGD_FUZZ_CHECK(r.sec >= 0 && r.usec >= 0 && r.usec <= 999999 && !r.interface.empty());
    if (!r.frame.error) LEGD_FUZZ_CHECK(legd::drivers::validate(r.frame) == legd::drivers::FrameError::kNone);
    std::string line;
    try {
      line = legd::canlog::format_record(r);
    } catch (const std::invalid_argument& e) {
      legd::fuzz::violated(e.what(), __FILE__, __LINE__);  // accepted, but cannot be written
    }
    LEGD_FUZZ_CHECK(legd::canlog::parse_record(line) == r);
  }
  return 0;
}
