#include "ArgParser.h"

#include <charconv>
#include <cmath>
#include <ostream>
#include <sstream>

namespace microsteer::cli {

ArgParser::ArgParser(std::string command, std::string summary)
    : command_(std::move(command)), summary_(std::move(summary)) {}

ArgParser& ArgParser::option(std::string name, std::string value_name, std::string help,
                             std::optional<std::string> default_value) {
    specs_.push_back({std::move(name), std::move(value_name), std::move(help),
                      std::move(default_value)});
    return *this;
}

ArgParser& ArgParser::flag(std::string name, std::string help) {
    specs_.push_back({std::move(name), "", std::move(help), std::nullopt});
    return *this;
}

ArgParser& ArgParser::positional(std::string name, std::string help) {
    positional_specs_.emplace_back(std::move(name), std::move(help));
    return *this;
}

ArgParser& ArgParser::restPositionals(std::string name, std::string help) {
    rest_spec_ = {std::move(name), std::move(help)};
    return *this;
}

const ArgParser::Spec* ArgParser::findSpec(std::string_view name) const {
    for (const Spec& s : specs_) {
        if (s.name == name) return &s;
    }
    return nullptr;
}

bool ArgParser::parse(const std::vector<std::string>& args, std::ostream& out) {
    std::size_t next_positional = 0;
    for (std::size_t i = 0; i < args.size(); ++i) {
        const std::string& a = args[i];
        if (a == "--help" || a == "-h") {
            out << help();
            return false;
        }
        if (a.rfind("--", 0) == 0 && a.size() > 2) {
            std::string name = a.substr(2);
            std::optional<std::string> inline_value;
            if (const auto eq = name.find('='); eq != std::string::npos) {
                inline_value = name.substr(eq + 1);
                name = name.substr(0, eq);
            }
            const Spec* spec = findSpec(name);
            if (!spec) throw UsageError(command_ + ": unknown flag --" + name + " (see --help)");
            if (spec->value_name.empty()) {
                if (inline_value) throw UsageError(command_ + ": --" + name + " takes no value");
                values_[name] = "1";
            } else if (inline_value) {
                values_[name] = *inline_value;
            } else {
                if (i + 1 >= args.size())
                    throw UsageError(command_ + ": --" + name + " needs a value <" +
                                     spec->value_name + ">");
                values_[name] = args[++i];
            }
            given_[name] = true;
            continue;
        }
        if (next_positional < positional_specs_.size()) {
            values_[positional_specs_[next_positional++].first] = a;
        } else if (rest_spec_) {
            rest_.push_back(a);
        } else {
            throw UsageError(command_ + ": unexpected argument '" + a + "' (see --help)");
        }
    }
    if (next_positional < positional_specs_.size())
        throw UsageError(command_ + ": missing <" + positional_specs_[next_positional].first +
                         "> (see --help)");
    for (const Spec& s : specs_) {
        if (!values_.count(s.name) && s.default_value) values_[s.name] = *s.default_value;
    }
    return true;
}

std::string ArgParser::help() const {
    std::ostringstream h;
    h << "usage: microsteer-cli " << command_;
    for (const auto& [name, text] : positional_specs_) h << " <" << name << ">";
    if (rest_spec_) h << " [" << rest_spec_->first << "...]";
    h << " [flags]\n\n" << summary_ << "\n";
    if (!positional_specs_.empty() || rest_spec_) h << "\narguments:\n";
    for (const auto& [name, text] : positional_specs_) h << "  " << name << "\n      " << text << "\n";
    if (rest_spec_) h << "  " << rest_spec_->first << "...\n      " << rest_spec_->second << "\n";
    h << "\nflags:\n";
    for (const Spec& s : specs_) {
        h << "  --" << s.name;
        if (!s.value_name.empty()) h << " <" << s.value_name << ">";
        h << "\n      " << s.help;
        if (s.default_value) h << " (default: " << *s.default_value << ")";
        h << "\n";
    }
    h << "  --help\n      show this help\n";
    return h.str();
}

bool ArgParser::has(const std::string& name) const { return values_.count(name) > 0; }

bool ArgParser::given(const std::string& name) const { return given_.count(name) > 0; }

std::optional<std::string> ArgParser::find(const std::string& name) const {
    const auto it = values_.find(name);
    if (it == values_.end()) return std::nullopt;
    return it->second;
}

std::string ArgParser::get(const std::string& name) const {
    const auto v = find(name);
    if (!v) throw UsageError(command_ + ": --" + name + " is required");
    return *v;
}

double ArgParser::getDouble(const std::string& name) const {
    const std::string text = get(name);
    double value = 0.0;
    const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec != std::errc{} || ptr != text.data() + text.size() || !std::isfinite(value))
        throw UsageError(command_ + ": --" + name + " expects a number, got '" + text + "'");
    return value;
}

long long ArgParser::getInt(const std::string& name) const {
    const std::string text = get(name);
    long long value = 0;
    const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec != std::errc{} || ptr != text.data() + text.size())
        throw UsageError(command_ + ": --" + name + " expects a whole number, got '" + text + "'");
    return value;
}

std::pair<double, double> parsePair(const std::string& text, const std::string& what) {
    const auto comma = text.find(',');
    if (comma == std::string::npos) throw UsageError(what + " expects X,Y, got '" + text + "'");
    auto number = [&](std::string_view part) {
        double v = 0.0;
        const auto [ptr, ec] = std::from_chars(part.data(), part.data() + part.size(), v);
        if (ec != std::errc{} || ptr != part.data() + part.size() || !std::isfinite(v))
            throw UsageError(what + " expects X,Y as two numbers, got '" + text + "'");
        return v;
    };
    const std::string_view t(text);
    return {number(t.substr(0, comma)), number(t.substr(comma + 1))};
}

}  // namespace microsteer::cli
