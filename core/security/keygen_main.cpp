// evoloco-keygen: writes a new random 32-byte key file (mode 0600) for security.key_file.
// Copy the same file to every host of the stack (simulator or robot driver, controller, tools).
#include <cstdio>

#include "core/config/config.h"
#include "core/security/message_auth.h"

int main(int argc, char** argv) {
  return evoloco::run_main("evoloco-keygen", [&] {
    namespace po = evoloco::po;
    evoloco::Config cfg("evoloco-keygen",
                        "writes a new random 32-byte key file (mode 0600) for "
                        "--security.key_file; never overwrites an existing file");
    cfg.options().add_options()("out", po::value<std::string>()->required(),
                                "path of the key file to create");
    if (!cfg.parse(argc, argv)) return 0;
    const auto path = cfg.get_path("out");
    evoloco::write_new_key_file(path);
    std::printf(
        "evoloco-keygen: wrote %s (32 bytes, mode 0600); give every process of the stack "
        "--security.key_file %s\n",
        path.c_str(), path.c_str());
    return 0;
  });
}
