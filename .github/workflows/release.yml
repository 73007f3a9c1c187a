# Wheels of the Python package `ballbot-fmu` (README, "Python"; docs/PYTHON.md) for Linux, Windows
# and macOS, built with maturin's action on a tag (or by hand). Each job first builds the FMUs
# for its own platform with fmu-build (so the wheel carries binaries/linux64, win64 or darwin64)
# and copies them into python/ballbot_fmu/fmus/, as .ci/wheel does, then builds the native module.
# The wheel is abi3 (CPython 3.9 and later): one per platform.
name: release

on:
  push:
    tags: ["v*"]
  workflow_dispatch:

jobs:
  wheels:
    name: wheel ${{ matrix.os }} ${{ matrix.target }}
    runs-on: ${{ matrix.os }}
    strategy:
      fail-fast: false
      matrix:
        include:
          - { os: ubuntu-22.04, target: x86_64 }
          - { os: windows-2022, target: x64 }
          - { os: macos-13, target: x86_64 }
          - { os: macos-14, target: aarch64 }
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          python-version: "3.11"
      - uses: actions/setup-node@v4
        with:
          node-version: "20"
      - name: The replay page's npm packages (ballbot-view's build script bundles them)
        run: npm ci --ignore-scripts --no-audit --no-fund --prefix crates/ballbot-view/web
      # Linux: the FMUs and the native module are built inside maturin's manylinux container (below),
      # so that both run on every glibc the wheel's tag promises.
      - name: FMUs for this platform
        if: runner.os != 'Linux'
        shell: bash
        run: |
          cargo run --release -p fmu-build
          mkdir -p python/ballbot_fmu/fmus/fmi3
          cp target/fmu/*.fmu python/ballbot_fmu/fmus/
          cp target/fmu/fmi3/*.fmu python/ballbot_fmu/fmus/fmi3/
      - uses: PyO3/maturin-action@v1
        with:
          target: ${{ matrix.target }}
          args: --release --out dist
          manylinux: "2_28"
          # In the container: libclang for the fmi crate's bindings, Node.js for the page, then
          # the FMUs as above.
          before-script-linux: |
            dnf install -y clang-devel nodejs npm
            cargo run --release -p fmu-build
            mkdir -p python/ballbot_fmu/fmus/fmi3
            cp target/fmu/*.fmu python/ballbot_fmu/fmus/
            cp target/fmu/fmi3/*.fmu python/ballbot_fmu/fmus/fmi3/
      - name: The wheel installs and runs the balance scenario
        shell: bash
        run: |
          python -m venv wheel-venv
          if [ -x wheel-venv/Scripts/python.exe ]; then py=wheel-venv/Scripts/python.exe; else py=wheel-venv/bin/python; fi
          "$py" -m pip install dist/*.whl
          "$py" -c "import ballbot_fmu; s = ballbot_fmu.summary(ballbot_fmu.run('balance')); print(s); assert s['fell_at_s'] is None"
      - uses: actions/upload-artifact@v4
        with:
          name: wheel-${{ matrix.os }}-${{ matrix.target }}
          path: dist/*.whl
