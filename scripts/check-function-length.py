#!/usr/bin/env python3
"""Lists C++ functions in src/ and ui/ whose definition is longer than a limit (80 lines).

A function's length is counted from the first line of its signature (after any
`template <...>` line) to the line of its closing brace, both included: the lines a reader
has to take in. Lambdas and local classes inside a function count toward that function.

A function may be exempted by a comment right above it (nothing but comments between the
comment and the signature) that says why:

    // function-length: one table of 40 named cases reads better whole

Exit status: 0 when no function without an exemption is over the limit, 1 when one is,
2 when a file cannot be parsed (unbalanced braces), which is reported, never skipped.

A function that is known to be too long and waits for its split may be listed in a file of
known cases (--known): one `path name max_lines reason...` per line, # for comments. It may
then be as long as listed, not longer; a listed function that is gone or back under the limit
is reported too, so the list only shrinks (CI runs the check with scripts/long-functions.txt).

    scripts/check-function-length.py              src/ and ui/ of this checkout
    scripts/check-function-length.py --known scripts/long-functions.txt
    scripts/check-function-length.py --all FILE   every function of FILE with its length
"""

import argparse
import pathlib
import re
import sys

EXEMPTION = re.compile(r"function-length:\s*\S")
CLASS_KEYWORDS = {"class", "struct", "union"}
ACCESS_WORDS = {"public", "protected", "private", "slots", "signals", "Q_SLOTS", "Q_SIGNALS"}


class Token:
    __slots__ = ("text", "line")

    def __init__(self, text, line):
        self.text = text
        self.line = line

    def __repr__(self):
        return f"{self.text}@{self.line}"


def tokenize(source):
    """Returns (tokens, comment_lines): code tokens with their 1-based lines, and for every
    line the text of the comments on it. Preprocessor lines are dropped, so a brace in a
    macro does not count; of an #if/#elif/#else only the first branch is read (none of an
    `#if 0`), so that braces balance as in one build."""
    tokens = []
    comments = {}
    i = 0
    line = 1
    n = len(source)
    at_line_start = True
    conditionals = []  # per open #if: whether its code is skipped
    while i < n:
        c = source[i]
        if c == "\n":
            line += 1
            i += 1
            at_line_start = True
            continue
        if c in " \t\r\f\v":
            i += 1
            continue
        if c == "#" and at_line_start:
            # Preprocessor directive, with its backslash continuations and comments.
            directive = re.match(r"#\s*(\w+)\s*(\w*)", source[i:i + 80])
            if directive:
                word, argument = directive.groups()
                if word in ("if", "ifdef", "ifndef"):
                    conditionals.append(word == "if" and argument == "0")
                elif word in ("elif", "else") and conditionals:
                    conditionals[-1] = True  # only the first branch is read
                elif word == "endif" and conditionals:
                    conditionals.pop()
            while i < n and source[i] != "\n":
                if source[i] == "\\" and i + 1 < n and source[i + 1] == "\n":
                    line += 1
                    i += 2
                    continue
                if source.startswith("/*", i):
                    end = source.find("*/", i + 2)
                    end = n if end < 0 else end + 2
                    line += source.count("\n", i, end)
                    i = end
                    continue
                if source.startswith("//", i):
                    break
                i += 1
            continue
        at_line_start = False
        if any(conditionals):
            end = source.find("\n", i)
            i = n if end < 0 else end
            continue
        if source.startswith("//", i):
            end = source.find("\n", i)
            end = n if end < 0 else end
            comments.setdefault(line, []).append(source[i:end])
            i = end
            continue
        if source.startswith("/*", i):
            end = source.find("*/", i + 2)
            end = n if end < 0 else end + 2
            text = source[i:end]
            for offset, part in enumerate(text.split("\n")):
                comments.setdefault(line + offset, []).append(part)
            line += text.count("\n")
            i = end
            continue
        raw = re.match(r'(?:u8|u|U|L)?R"([^()\\ ]{0,16})\(', source[i:i + 40])
        if raw:
            closing = ")" + raw.group(1) + '"'
            end = source.find(closing, i + raw.end())
            end = n if end < 0 else end + len(closing)
            tokens.append(Token('""', line))
            line += source.count("\n", i, end)
            i = end
            continue
        if c == '"' or c == "'":
            j = i + 1
            while j < n and source[j] != c:
                if source[j] == "\\":
                    j += 1
                elif source[j] == "\n":
                    break  # unterminated: stop at the line end
                j += 1
            tokens.append(Token('""' if c == '"' else "''", line))
            i = j + 1
            continue
        if c.isdigit() or (c == "." and i + 1 < n and source[i + 1].isdigit()):
            # pp-number, which takes digit separators (1'000) and exponents (1e-3).
            j = i + 1
            while j < n:
                if source[j] in "eEpP" and j + 1 < n and source[j + 1] in "+-":
                    j += 2
                elif source[j].isalnum() or source[j] in "_.'":
                    j += 1
                else:
                    break
            tokens.append(Token(source[i:j], line))
            i = j
            continue
        if c.isalpha() or c == "_":
            j = i + 1
            while j < n and (source[j].isalnum() or source[j] == "_"):
                j += 1
            word = source[i:j]
            if j < n and source[j] in "\"'" and word in ("u8", "u", "U", "L"):
                i = j  # encoding prefix of a literal: the literal follows
                continue
            tokens.append(Token(word, line))
            i = j
            continue
        if source.startswith("::", i):
            tokens.append(Token("::", line))
            i += 2
            continue
        if source.startswith("->", i):
            tokens.append(Token("->", line))
            i += 2
            continue
        tokens.append(Token(c, line))
        i += 1
    return tokens, comments


class Function:
    def __init__(self, name, head_line, first_line, open_line, close_line):
        self.name = name
        self.head_line = head_line
        self.first_line = first_line
        self.open_line = open_line
        self.close_line = close_line
        self.exemption = None

    @property
    def length(self):
        return self.close_line - self.first_line + 1


class ParseError(Exception):
    pass


class Parser:
    """Walks declarations at namespace and class scope. Each declaration is read up to its
    `;` or its `{`; what comes before the brace decides what the brace opens."""

    def __init__(self, tokens):
        self.tokens = tokens
        self.functions = []

    def skip_balanced(self, i):
        """i is at an opening bracket; returns the index after its partner."""
        pairs = {"{": "}", "(": ")", "[": "]"}
        stack = []
        while i < len(self.tokens):
            t = self.tokens[i].text
            if t in pairs:
                stack.append(pairs[t])
            elif t in ("}", ")", "]"):
                if not stack or stack.pop() != t:
                    raise ParseError(f"line {self.tokens[i].line}: unmatched '{t}'")
                if not stack:
                    return i + 1
            i += 1
        raise ParseError("unbalanced brackets at end of file")

    def parse_scope(self, i, prefix, closing):
        """Parses declarations until the `}` of this scope (or the end of the file)."""
        while i < len(self.tokens):
            t = self.tokens[i].text
            if t == "}":
                if closing:
                    return i + 1
                raise ParseError(f"line {self.tokens[i].line}: '}}' without '{{'")
            if t == ";":
                i += 1
                continue
            i = self.parse_declaration(i, prefix)
        if closing:
            raise ParseError("scope not closed at end of file")
        return i

    def parse_declaration(self, start, prefix):
        head = []  # top-level tokens of this declaration so far
        in_initializer_list = False  # after `) :` of a constructor
        i = start
        while i < len(self.tokens):
            tok = self.tokens[i]
            t = tok.text
            if t == ";":
                return i + 1
            if t == "}":
                return i  # end of enclosing scope (declaration without `;`, e.g. a macro)
            if t in ("(", "["):
                end = self.skip_balanced(i)
                head.append(Token(t + "...", tok.line))
                i = end
                continue
            if t == ":" and head and all(h.text in ACCESS_WORDS for h in head):
                head = []  # `public:`, `private slots:`: not part of the next declaration
                i += 1
                continue
            if t == ":" and head and head[-1].text.endswith("...") and head[-1].text[0] == "(":
                in_initializer_list = True
            if t == "{":
                kind = self.classify(head, in_initializer_list)
                if kind == "scope":
                    name = self.scope_name(head)
                    i = self.parse_scope(i + 1, prefix + name, closing=True)
                    if not any(h.text in CLASS_KEYWORDS for h in head):
                        return i  # namespaces end at their brace
                    head = [Token("}", 0)]
                    continue
                if kind == "function":
                    end = self.skip_balanced(i)
                    first = self.first_line(head)
                    self.functions.append(
                        Function(prefix + self.function_name(head), head[0].line, first, tok.line,
                                 self.tokens[end - 1].line))
                    return end
                # An initializer, an enum body or a member's brace initializer.
                end = self.skip_balanced(i)
                head.append(Token("{...}", tok.line))
                i = end
                continue
            head.append(tok)
            i += 1
        return i

    @staticmethod
    def without_template_header(head):
        if not head or head[0].text != "template":
            return head
        depth = 0
        for k, h in enumerate(head):
            if h.text == "<":
                depth += 1
            elif h.text == ">":
                depth -= 1
                if depth == 0:
                    return Parser.without_template_header(head[k + 1:])
        return head

    def classify(self, head, in_initializer_list):
        head = self.without_template_header(head)
        words = [h.text for h in head]
        if not words:
            return "other"  # a bare block
        if "namespace" in words[:3] or (words[0] == "extern" and words[1:] == ['""']):
            return "scope"
        if "=" in self.without_operator_names(words):
            return "other"
        if words[0] == "enum" or (words[0] == "typedef" and "enum" in words):
            return "other"
        first_paren = next((k for k, w in enumerate(words) if w == "(..."), None)
        first_class = next((k for k, w in enumerate(words) if w in CLASS_KEYWORDS), None)
        if first_class is not None and (first_paren is None or ":" in words[first_class:first_paren]):
            return "scope"
        if first_paren is None:
            return "other"  # brace initialisation of a variable: `int x{3}`
        if in_initializer_list and words[-1] not in ("(...", "{...}"):
            return "other"  # `member_{...}` inside a constructor's initializer list
        return "function"

    @staticmethod
    def without_operator_names(words):
        """words without the symbols of `operator=`, `operator==` etc., up to its `(`."""
        kept = []
        in_operator_name = False
        for w in words:
            if w == "operator":
                in_operator_name = True
            elif in_operator_name and w == "(...":
                in_operator_name = kept[-1] != "operator"  # `operator()(` goes on to its `(`
            elif in_operator_name:
                continue
            kept.append(w)
        return kept

    @staticmethod
    def first_line(head):
        stripped = Parser.without_template_header(head)
        return (stripped[0] if stripped else head[0]).line

    @staticmethod
    def scope_name(head):
        words = [h.text for h in Parser.without_template_header(head)]
        for k, w in enumerate(words):
            if w in CLASS_KEYWORDS or w == "namespace":
                rest = [x for x in words[k + 1:] if re.match(r"[A-Za-z_]", x)
                        and x not in ("final", "inline", "alignas")]
                if w == "namespace":
                    return ""  # namespaces are left out of names, to keep them short
                return (rest[0] + "::") if rest else ""
        return ""

    @staticmethod
    def function_name(head):
        words = [h.text for h in Parser.without_template_header(head)]
        k = next(k for k, w in enumerate(words) if w == "(...")
        if k > 0 and words[k - 1] == "operator":
            k = next(j for j in range(k + 1, len(words)) if words[j] == "(...")
        name = []
        j = k - 1
        while j >= 0:
            w = words[j]
            if w == "::" or w == "~" or re.match(r"[A-Za-z_]\w*$", w) or (
                    name and name[0] == "::" and w == ">"):
                if re.match(r"[A-Za-z_]\w*$", w) and name and re.match(r"[A-Za-z_]", name[0]):
                    break  # two words in a row: the first is the return type
                name.insert(0, w)
                j -= 1
                continue
            if "operator" in words[:k] and j > words.index("operator"):
                name.insert(0, w)
                j -= 1
                continue
            break
        return "".join(name).replace("(...", "()").replace("[...", "[]") or "(unnamed)"


def find_exemption(fn, comments, code_lines):
    """The reason of an exemption comment in the comment lines right above the signature
    (lines with a comment and no code) or above its `template <...>` line."""
    line = fn.head_line - 1
    block = []
    while line >= 1 and line in comments and line not in code_lines:
        block.insert(0, " ".join(comments[line]))
        line -= 1
    text = " ".join(part.strip(" /*") for part in block)
    if not EXEMPTION.search(text):
        return None
    return text.split("function-length:", 1)[1].strip()


def functions_of(path):
    source = path.read_text(encoding="utf-8", errors="replace")
    tokens, comments = tokenize(source)
    parser = Parser(tokens)
    parser.parse_scope(0, "", closing=False)
    code_lines = {t.line for t in tokens}
    for fn in parser.functions:
        fn.exemption = find_exemption(fn, comments, code_lines)
    return parser.functions


def read_known(path):
    """{(path, name): (max_lines, reason)} from a file of known long functions."""
    known = {}
    for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        parts = line.split(None, 3)
        if len(parts) < 4 or not parts[2].isdigit():
            raise SystemExit(f"{path}:{number}: expected `path name max_lines reason`")
        known[(parts[0], parts[1])] = (int(parts[2]), parts[3])
    return known


def main():
    here = pathlib.Path(__file__).resolve().parent.parent
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("paths", nargs="*", help="files or folders (default: src and ui)")
    ap.add_argument("--limit", type=int, default=80, help="longest allowed function (lines)")
    ap.add_argument("--all", action="store_true", help="list every function with its length")
    ap.add_argument("--known", type=pathlib.Path, help="file of known long functions")
    args = ap.parse_args()
    known = read_known(args.known) if args.known else {}
    known_seen = set()

    roots = [pathlib.Path(p) for p in args.paths] or [here / "src", here / "ui"]
    files = []
    for root in roots:
        files += [root] if root.is_file() else sorted(root.rglob("*.cpp"))

    over = 0
    exempt = 0
    broken = 0
    for path in files:
        try:
            shown = path.resolve().relative_to(here)
        except ValueError:
            shown = path
        try:
            functions = functions_of(path)
        except ParseError as error:
            print(f"{shown}: cannot parse: {error}", file=sys.stderr)
            broken += 1
            continue
        for fn in functions:
            if args.all:
                print(f"{shown}:{fn.first_line}: {fn.name}: {fn.length} lines "
                      f"(body {fn.open_line}-{fn.close_line})")
            elif fn.length > args.limit:
                key = (str(shown), fn.name)
                if key in known and fn.length <= known[key][0]:
                    known_seen.add(key)
                    exempt += 1
                    print(f"{shown}:{fn.first_line}: {fn.name}: {fn.length} lines "
                          f"(known, at most {known[key][0]}: {known[key][1]})")
                elif fn.exemption:
                    exempt += 1
                    print(f"{shown}:{fn.first_line}: {fn.name}: {fn.length} lines "
                          f"(exempt: {fn.exemption})")
                else:
                    over += 1
                    print(f"{shown}:{fn.first_line}: {fn.name}: {fn.length} lines")
    for key in sorted(set(known) - known_seen):
        if not args.all:
            over += 1
            print(f"{key[0]}: {key[1]}: listed as known but not over {args.limit} lines "
                  f"(or longer than listed, above): update {args.known}")
    if not args.all:
        print(f"{over} function(s) over {args.limit} lines, {exempt} exempt, "
              f"in {len(files)} files", file=sys.stderr)
    if broken:
        return 2
    return 1 if over else 0


if __name__ == "__main__":
    sys.exit(main())
