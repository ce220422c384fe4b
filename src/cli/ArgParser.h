#pragma once
// A small declarative command-line parser shared by every microsteer-cli subcommand, so that
// every command documents its flags the same way and reports a bad flag in one line.

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace microsteer::cli {

// Thrown for a bad flag or value; main() prints its message in one line and exits with 2.
class UsageError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

class ArgParser {
public:
    ArgParser(std::string command, std::string summary);

    // --name VALUE
    ArgParser& option(std::string name, std::string value_name, std::string help,
                      std::optional<std::string> default_value = std::nullopt);
    // --name (no value)
    ArgParser& flag(std::string name, std::string help);
    // A positional argument (required, in order).
    ArgParser& positional(std::string name, std::string help);
    // Any number of further positional arguments after the declared ones.
    ArgParser& restPositionals(std::string name, std::string help);

    // Throws UsageError. Returns false when --help was given (help already written to `out`).
    bool parse(const std::vector<std::string>& args, std::ostream& out);

    std::string help() const;

    bool has(const std::string& name) const;  // flag given, or option given / defaulted
    bool given(const std::string& name) const;  // the user wrote it
    std::string get(const std::string& name) const;  // throws UsageError when absent
    std::optional<std::string> find(const std::string& name) const;
    double getDouble(const std::string& name) const;  // validated, names the flag on error
    long long getInt(const std::string& name) const;
    const std::vector<std::string>& rest() const { return rest_; }

private:
    struct Spec {
        std::string name;
        std::string value_name;  // empty for flags
        std::string help;
        std::optional<std::string> default_value;
    };
    const Spec* findSpec(std::string_view name) const;

    std::string command_;
    std::string summary_;
    std::vector<Spec> specs_;
    std::vector<std::pair<std::string, std::string>> positional_specs_;
    std::optional<std::pair<std::string, std::string>> rest_spec_;
    std::map<std::string, std::string> values_;
    std::map<std::string, bool> given_;
    std::vector<std::string> rest_;
};

// Parses "X,Y" into two numbers; names `what` on error.
std::pair<double, double> parsePair(const std::string& text, const std::string& what);

}  // namespace microsteer::cli
