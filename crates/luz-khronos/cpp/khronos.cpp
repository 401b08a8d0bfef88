// glslang and SPIRV-Tools in process, called as glslangValidator and spirv-val call them, so
// that the verdict and the log are theirs: see src/lib.rs.
#include <glslang/Public/ResourceLimits.h>
#include <glslang/Public/ShaderLang.h>
#include <glslang/SPIRV/GlslangToSpv.h>
#include <spirv-tools/libspirv.hpp>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

namespace {

// What glslangValidator's PutsIfNonEmpty does: the text and a newline, when there is text.
void puts_if_non_empty(std::string& out, const char* text) {
    if (text != nullptr && text[0] != '\0') {
        out += text;
        out += '\n';
    }
}

char* copy_out(const std::string& text) {
    char* out = static_cast<char*>(std::malloc(text.size() + 1));
    if (out != nullptr) {
        std::memcpy(out, text.data(), text.size());
        out[text.size()] = '\0';
    }
    return out;
}

}  // namespace

extern "C" {

struct luz_glslang_request {
    int stage;           // EShLanguage
    int spirv;           // -V: Vulkan rules, SPIR-V out
    int client_version;  // glslang::EShTargetClientVersion (with spirv)
    int target_version;  // glslang::EShTargetLanguageVersion (with spirv)
    int relaxed;         // -R
    int auto_map;        // --auto-map-bindings --auto-map-locations
    const char* source;
    size_t source_len;
};

struct luz_answer {
    int ok;
    char* log;  // malloc'd, NUL-terminated
    uint32_t* words;  // malloc'd, or null
    size_t word_count;
};

// glslangValidator's compile and link of one source read from stdin (`--stdin -S stage`).
static void glslang_unguarded(const luz_glslang_request* request, luz_answer* answer) {
    static std::once_flag initialized;
    std::call_once(initialized, [] { glslang::InitializeProcess(); });

    const auto stage = static_cast<EShLanguage>(request->stage);
    std::string log;
    int messages = EShMsgDefault;
    bool ok = true;
    std::vector<unsigned int> spirv;
    {
        glslang::TShader shader(stage);
        const char* strings[] = {request->source};
        const int lengths[] = {static_cast<int>(request->source_len)};
        const char* names[] = {"stdin"};
        // The source is `stdin` in glslangValidator's messages under -V, string 0 without.
        if (request->spirv) {
            shader.setStringsWithLengthsAndNames(strings, lengths, names, 1);
        } else {
            shader.setStringsWithLengths(strings, lengths, 1);
        }
        if (request->spirv) {
            messages |= EShMsgSpvRules | EShMsgVulkanRules;
            shader.setEnvInput(glslang::EShSourceGlsl, stage, glslang::EShClientVulkan, 100);
            shader.setEnvClient(glslang::EShClientVulkan,
                                static_cast<glslang::EShTargetClientVersion>(request->client_version));
            shader.setEnvTarget(glslang::EShTargetSpv,
                                static_cast<glslang::EShTargetLanguageVersion>(request->target_version));
            if (request->relaxed) {
                shader.setEnvInputVulkanRulesRelaxed();
            }
        }
        if (request->auto_map) {
            shader.setAutoMapBindings(true);
            shader.setAutoMapLocations(true);
        }
        glslang::TShader::ForbidIncluder includer;
        const bool compiled = shader.parse(GetDefaultResources(), 100, false,
                                           static_cast<EShMessages>(messages), includer);
        ok = compiled;
        // glslangValidator names the source (`stdin`) before its log; without -V, only when
        // there is a log.
        const bool quiet = !request->spirv && shader.getInfoLog()[0] == '\0' &&
                           shader.getInfoDebugLog()[0] == '\0';
        if (!quiet) {
            log += "stdin\n";
        }
        puts_if_non_empty(log, shader.getInfoLog());
        puts_if_non_empty(log, shader.getInfoDebugLog());

        // glslangValidator links only to make SPIR-V (-V), or when asked to (-l).
        if (request->spirv) {
            glslang::TProgram program;
            program.addShader(&shader);
            if (!program.link(static_cast<EShMessages>(messages))) {
                ok = false;
            }
            if (!program.mapIO()) {
                ok = false;
            }
            puts_if_non_empty(log, program.getInfoLog());
            puts_if_non_empty(log, program.getInfoDebugLog());
            if (!ok) {
                log += "SPIR-V is not generated for failed compile or link\n";
            } else if (program.getIntermediate(stage) != nullptr) {
                spv::SpvBuildLogger logger;
                glslang::SpvOptions options;
                glslang::GlslangToSpv(*program.getIntermediate(stage), spirv, &logger, &options);
                log += logger.getAllMessages();
            }
        }
    }
    answer->ok = ok ? 1 : 0;
    answer->log = copy_out(log);
    answer->word_count = spirv.size();
    answer->words = nullptr;
    if (!spirv.empty()) {
        answer->words = static_cast<uint32_t*>(std::malloc(spirv.size() * sizeof(uint32_t)));
        if (answer->words != nullptr) {
            std::memcpy(answer->words, spirv.data(), spirv.size() * sizeof(uint32_t));
        }
    }
}

// spirv-val's check of one module (`spirv-val --target-env ENV -`), its messages as it prints
// them. ok is -1 when ENV is not an environment SPIRV-Tools knows.
static void spirv_val_unguarded(const char* env_name, const uint32_t* words, size_t word_count, luz_answer* answer) {
    spv_target_env env;
    answer->words = nullptr;
    answer->word_count = 0;
    if (!spvParseTargetEnv(env_name, &env)) {
        answer->ok = -1;
        answer->log = copy_out(std::string("unknown target environment ") + env_name);
        return;
    }
    std::ostringstream log;
    spvtools::SpirvTools tools(env);
    tools.SetMessageConsumer([&log](spv_message_level_t level, const char*,
                                    const spv_position_t& position, const char* message) {
        switch (level) {
            case SPV_MSG_FATAL:
            case SPV_MSG_INTERNAL_ERROR:
            case SPV_MSG_ERROR:
                log << "error: line " << position.index << ": " << message << "\n";
                break;
            case SPV_MSG_WARNING:
                log << "warning: line " << position.index << ": " << message << "\n";
                break;
            case SPV_MSG_INFO:
                log << "info: line " << position.index << ": " << message << "\n";
                break;
            default:
                break;
        }
    });
    spvtools::ValidatorOptions options;
    const bool ok = tools.Validate(words, word_count, options);
    answer->ok = ok ? 1 : 0;
    answer->log = copy_out(log.str());
}

// A C++ exception (std::bad_alloc on a source that makes glslang allocate without bound) must
// not cross into Rust, which aborts on one: it is answered as `ok = -2`, its words the log.
static void threw(luz_answer* answer, const char* what) {
    answer->ok = -2;
    answer->log = copy_out(std::string("the tool threw a C++ exception: ") + what);
    answer->words = nullptr;
    answer->word_count = 0;
}

void luz_glslang(const luz_glslang_request* request, luz_answer* answer) {
    try {
        glslang_unguarded(request, answer);
    } catch (const std::exception& e) {
        threw(answer, e.what());
    } catch (...) {
        threw(answer, "unknown");
    }
}

void luz_spirv_val(const char* env_name, const uint32_t* words, size_t word_count, luz_answer* answer) {
    try {
        spirv_val_unguarded(env_name, words, word_count, answer);
    } catch (const std::exception& e) {
        threw(answer, e.what());
    } catch (...) {
        threw(answer, "unknown");
    }
}

void luz_answer_free(luz_answer* answer) {
    std::free(answer->log);
    std::free(answer->words);
    answer->log = nullptr;
    answer->words = nullptr;
}

}  // extern "C"
