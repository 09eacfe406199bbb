// The small CSV dialect of lindelta's measurement and pose files: a header of
// column names, then rows of numbers separated by commas (spaces around a
// field allowed, blank lines skipped). Errors name the file and the line.
#pragma once
#include <string>
#include <string_view>
#include <vector>

namespace lindelta::calibrate::csv {

struct Table {
  std::string path;
  std::vector<std::string_view> header;
  struct Row {
    int line = 0;
    std::vector<std::string_view> fields;
  };
  std::vector<Row> rows;

  // Column of `name`, −1 if absent; a name twice is an error.
  int column(const char* name) const;
  // The number in column `c` of `row`; not a finite number is an error naming `name`.
  double number(const Row& row, int c, const char* name) const;
};

// `text` must outlive the table (fields are views into it); `what` names the
// file's kind in messages ("MEAS.csv starts with d1,d2,d3,x,y,z").
Table parse(std::string_view text, const std::string& path, const char* what);
std::string read(const std::string& path);

}  // namespace lindelta::calibrate::csv
