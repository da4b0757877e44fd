/* The scene language (docs/scene-language.md): Flex scanner, reentrant, generated at
   build time into the build tree. Tracks line:column in SceneParseContext::loc (Bison's
   location type), reads `include "file"` itself by switching input buffers, so an
   included file's tokens are spliced in where the include stands and carry their own
   file name. Never exits: a Flex fatal error throws, bad input becomes a diagnostic. */
%top{
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
}

%{
#include "scene_parser.hpp"
#include "scene/scene_parse_context.h"

#define YY_FATAL_ERROR(msg) throw std::runtime_error(std::string("scene scanner: ") + (msg))
#define YY_USER_ACTION ctx.loc.columns(static_cast<int>(yyleng));

using Parser = tomato::grammar::SceneParser;
// At the end of a buffer: the end of the input, or back to the including file.
#define END_OF_BUFFER()                                                               \
    do {                                                                              \
        if (ctx.include_buffers.empty()) return Parser::make_END(ctx.loc);            \
        yy_delete_buffer(YY_CURRENT_BUFFER, yyscanner);                               \
        yy_switch_to_buffer(static_cast<YY_BUFFER_STATE>(ctx.include_buffers.back()), \
                            yyscanner);                                               \
        ctx.include_buffers.pop_back();                                               \
        ctx.leaveInclude();                                                           \
        ctx.loc.step();                                                               \
    } while (0)
namespace {
// Decodes the body of a string literal (quotes excluded); reports bad escapes.
std::string decodeString(const char* s, std::size_t n, tomato::grammar::SceneParseContext& ctx);
Parser::symbol_type numberToken(const char* text, std::size_t n,
                                tomato::grammar::SceneParseContext& ctx);
std::string describeChar(unsigned char c);
}
%}

%option reentrant noyywrap nounput noinput never-interactive batch 8bit nodefault
%option prefix="tomato_scene_"
%option extra-type="tomato::grammar::SceneParseContext*"
%option warn

%x INCLUDE

DIGITS   [0-9]+
NUMBER   [-+]?({DIGITS}\.?[0-9]*|\.{DIGITS})([eE][-+]?{DIGITS})?
BADNUM   [-+]?\.?[0-9][0-9A-Za-z_.]*([eE][-+][0-9A-Za-z_.]*)?
NAME     [A-Za-z_][A-Za-z0-9_]*
STRING   \"([^"\\\n]|\\.)*\"
OPENSTR  \"([^"\\\n]|\\.)*\\?

%%

%{
    ctx.loc.step();
%}

<INITIAL,INCLUDE>[ \t\r\f\v]+   { ctx.loc.step(); }
<INITIAL,INCLUDE>\n+            { ctx.loc.lines(static_cast<int>(yyleng)); ctx.loc.step(); }
<INITIAL,INCLUDE>"#"[^\n]*      { ctx.loc.step(); }

"{"             { return Parser::make_LBRACE(ctx.loc); }
"}"             { return Parser::make_RBRACE(ctx.loc); }
"include"       { ctx.include_at = ctx.loc; BEGIN(INCLUDE); ctx.loc.step(); }
{NUMBER}        { return numberToken(yytext, yyleng, ctx); }
{BADNUM}        {
                    ctx.syntaxError(ctx.loc, std::string("bad number '") + yytext +
                                    "', expected digits with an optional '.', fraction "
                                    "and exponent, as in 2, -0.5 or 1e-6");
                    return Parser::make_NUMBER(0.0, ctx.loc);
                }
{NAME}          {
                    const int kind = tomato::grammar::keywordToken(std::string_view(yytext, yyleng));
                    if (kind < 0) return Parser::make_NAME(std::string(yytext, yyleng), ctx.loc);
                    return Parser::symbol_type(kind, std::string(yytext, yyleng), ctx.loc);
                }
{STRING}        { return Parser::make_STRING(decodeString(yytext + 1, yyleng - 2, ctx), ctx.loc); }
{OPENSTR}       {
                    ctx.syntaxError(ctx.loc, "unterminated string: a string must end with '\"' "
                                             "on the line where it starts");
                    std::size_t n = yyleng - 1;
                    if (n > 0 && yytext[yyleng - 1] == '\\') --n;
                    return Parser::make_STRING(decodeString(yytext + 1, n, ctx), ctx.loc);
                }
.               {
                    ctx.syntaxError(ctx.loc, "unexpected character " +
                                    describeChar(static_cast<unsigned char>(yytext[0])));
                    ctx.loc.step();
                }

<INCLUDE>{STRING}   {
                    BEGIN(INITIAL);
                    const std::string path = decodeString(yytext + 1, yyleng - 2, ctx);
                    std::string text;
                    if (ctx.enterInclude(path, ctx.include_at, text)) {
                        ctx.include_buffers.push_back(YY_CURRENT_BUFFER);
                        yy_scan_bytes(text.data(), static_cast<int>(text.size()), yyscanner);
                    }
                    ctx.loc.step();
                }
<INCLUDE>.|{OPENSTR} {
                    /* Give the offending text back and read it as usual. */
                    ctx.loc.end = ctx.loc.begin;
                    yyless(0);
                    BEGIN(INITIAL);
                    ctx.syntaxError(ctx.include_at, "include needs a file name in quotes, "
                                                    "as in include \"common.tomato\"");
                }
<INCLUDE><<EOF>>    {
                    BEGIN(INITIAL);
                    ctx.syntaxError(ctx.include_at, "include needs a file name in quotes, "
                                                    "as in include \"common.tomato\"");
                    END_OF_BUFFER();
                }
<<EOF>>         { END_OF_BUFFER(); }

%%

namespace {

std::string describeChar(unsigned char c) {
    if (c >= 0x21 && c < 0x7f) return std::string("'") + static_cast<char>(c) + "'";
    char buf[8];
    std::snprintf(buf, sizeof buf, "0x%02x", c);
    return std::string("byte ") + buf;
}

std::string decodeString(const char* s, std::size_t n, tomato::grammar::SceneParseContext& ctx) {
    std::string out;
    out.reserve(n);
    bool reported = false;
    for (std::size_t i = 0; i < n; ++i) {
        if (s[i] != '\\' || i + 1 == n) {
            if (s[i] != '\\') out += s[i];
            continue;
        }
        const char e = s[++i];
        switch (e) {
            case 'n': out += '\n'; break;
            case 't': out += '\t'; break;
            case 'r': out += '\r'; break;
            case '"': out += '"'; break;
            case '\\': out += '\\'; break;
            default:
                if (!reported) {
                    ctx.syntaxError(ctx.loc, "unknown escape '\\" +
                                                 std::string(1, e) +
                                                 "' in string, expected \\\" \\\\ \\n \\t or \\r");
                    reported = true;
                }
                out += e;
        }
    }
    return out;
}

Parser::symbol_type numberToken(const char* text, std::size_t n,
                                tomato::grammar::SceneParseContext& ctx) {
    const char* first = text;
    const char* last = text + n;
    if (*first == '+') ++first;
    double v = 0;
    auto [ptr, ec] = std::from_chars(first, last, v);
    if (ec == std::errc::result_out_of_range) {
        // Underflow to a subnormal or zero is fine; overflow is not.
        const std::string copy(first, last);
        v = std::strtod(copy.c_str(), nullptr);
        if (!(v < HUGE_VAL && v > -HUGE_VAL)) {
            ctx.syntaxError(ctx.loc, "number '" + std::string(text, n) +
                                         "' is out of range (at most about 1.8e308)");
            v = 0;
        }
    } else if (ec != std::errc() || ptr != last) {
        ctx.syntaxError(ctx.loc, "bad number '" + std::string(text, n) + "'");
        v = 0;
    }
    return Parser::make_NUMBER(v, ctx.loc);
}

}  // namespace

namespace tomato::grammar {

// Runs the scanner and the parser over `text`, the root file's contents. Buffers of
// suspended includes are freed whatever happens (the parser may throw).
void runSceneGrammar(const std::string& text, SceneParseContext& ctx) {
    yyscan_t scanner = nullptr;
    if (yylex_init_extra(&ctx, &scanner) != 0) throw std::runtime_error("scene scanner: out of memory");
    struct Cleanup {
        yyscan_t scanner;
        SceneParseContext& ctx;
        ~Cleanup() {
            for (void* b : ctx.include_buffers) yy_delete_buffer(static_cast<YY_BUFFER_STATE>(b), scanner);
            ctx.include_buffers.clear();
            yylex_destroy(scanner);
        }
    } cleanup{scanner, ctx};
    yy_scan_bytes(text.data(), static_cast<int>(text.size()), scanner);
    SceneParser parser(scanner, ctx);
    parser.parse();
}

}  // namespace tomato::grammar
