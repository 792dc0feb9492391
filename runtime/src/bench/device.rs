//! What the bench ran on, without GL: operating system, board or phone model, CPU model and core
//! count; and pinning the process to one core for the low-end profile.
//!
//! The parsers take the text of `/proc/cpuinfo` and the kernel's CPU lists, so they are tested on
//! samples from the devices people have (x86 desktops, Raspberry Pi, Android phones).

/// The machine the figures come from.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Device {
    /// `linux`, `android`, … (Rust's `target_os`).
    pub os: &'static str,
    /// `x86_64`, `aarch64`, `arm`, …
    pub arch: &'static str,
    /// Board or phone: "Raspberry Pi 4 Model B Rev 1.4", "Xiaomi Redmi 9A"; `None` if unknown.
    pub model: Option<String>,
    /// CPU: "Intel(R) Xeon(R) Processor", "4x Cortex-A72 (BCM2835)"; `None` if unknown.
    pub cpu_model: Option<String>,
    /// CPUs the system has online (the process may be allowed fewer: the report's `cpus`).
    pub cpus_online: Option<usize>,
}

impl Device {
    /// Read what the system tells about itself.
    pub fn probe() -> Device {
        let cpuinfo = std::fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
        let cpu_model = cpu_model(&cpuinfo);
        let model = board_model().or_else(|| cpuinfo_field(&cpuinfo, "Model"));
        #[cfg(target_os = "android")]
        let (model, cpu_model) = android::refine(model, cpu_model, &cpuinfo);
        Device {
            os: std::env::consts::OS,
            arch: std::env::consts::ARCH,
            model,
            cpu_model,
            cpus_online: std::fs::read_to_string("/sys/devices/system/cpu/online")
                .ok()
                .and_then(|s| cpu_list_len(s.trim())),
        }
    }
}

/// How many CPUs a kernel CPU list names: `0-3,6` → 5.
pub fn cpu_list_len(list: &str) -> Option<usize> {
    let mut n = 0;
    for part in list.split(',') {
        match part.split_once('-') {
            Some((a, b)) => {
                let (a, b) = (
                    a.trim().parse::<usize>().ok()?,
                    b.trim().parse::<usize>().ok()?,
                );
                n += b.checked_sub(a)? + 1;
            }
            None => {
                part.trim().parse::<usize>().ok()?;
                n += 1;
            }
        }
    }
    Some(n)
}

/// The first `key : value` line of `/proc/cpuinfo` text.
pub fn cpuinfo_field(cpuinfo: &str, key: &str) -> Option<String> {
    cpuinfo.lines().find_map(|l| {
        let (k, v) = l.split_once(':')?;
        (k.trim() == key && !v.trim().is_empty()).then(|| v.trim().to_string())
    })
}

/// Core names by (implementer, part) as Linux reports them (ARM's and Qualcomm's common ones).
fn core_name(implementer: u32, part: u32) -> Option<&'static str> {
    Some(match (implementer, part) {
        (0x41, 0xb76) => "ARM1176",
        (0x41, 0xc07) => "Cortex-A7",
        (0x41, 0xc09) => "Cortex-A9",
        (0x41, 0xc0f) => "Cortex-A15",
        (0x41, 0xd03) => "Cortex-A53",
        (0x41, 0xd04) => "Cortex-A35",
        (0x41, 0xd05) => "Cortex-A55",
        (0x41, 0xd07) => "Cortex-A57",
        (0x41, 0xd08) => "Cortex-A72",
        (0x41, 0xd09) => "Cortex-A73",
        (0x41, 0xd0a) => "Cortex-A75",
        (0x41, 0xd0b) => "Cortex-A76",
        (0x41, 0xd0d) => "Cortex-A77",
        (0x41, 0xd41) => "Cortex-A78",
        (0x41, 0xd44) => "Cortex-X1",
        (0x41, 0xd46) => "Cortex-A510",
        (0x41, 0xd47) => "Cortex-A710",
        (0x41, 0xd48) => "Cortex-X2",
        (0x41, 0xd4d) => "Cortex-A715",
        (0x41, 0xd4e) => "Cortex-X3",
        (0x41, 0xd80) => "Cortex-A520",
        (0x41, 0xd81) => "Cortex-A720",
        (0x41, 0xd82) => "Cortex-X4",
        (0x51, 0x800) => "Kryo 2xx Gold",
        (0x51, 0x801) => "Kryo 2xx Silver",
        (0x51, 0x802) => "Kryo 3xx Gold",
        (0x51, 0x803) => "Kryo 3xx Silver",
        (0x51, 0x804) => "Kryo 4xx Gold",
        (0x51, 0x805) => "Kryo 4xx Silver",
        _ => return None,
    })
}

fn hex(v: &str) -> Option<u32> {
    u32::from_str_radix(v.trim().trim_start_matches("0x"), 16).ok()
}

/// The CPU as `/proc/cpuinfo` describes it: the x86 `model name`; on ARM the cores by kind
/// ("4x Cortex-A55 + 4x Cortex-A76", in the order the kernel lists them) with the `Hardware`
/// line after them if there is one; else whatever name line there is.
pub fn cpu_model(cpuinfo: &str) -> Option<String> {
    let model_name = cpuinfo_field(cpuinfo, "model name");
    if let Some(m) = &model_name {
        // ARM kernels put a generic "ARMv7 Processor rev 3 (v7l)" here; the parts say more.
        if !m.starts_with("ARMv") {
            return model_name;
        }
    }
    // (name, count) in the order of first appearance.
    let mut cores: Vec<(String, usize)> = Vec::new();
    let mut implementer = None;
    for line in cpuinfo.lines() {
        let Some((k, v)) = line.split_once(':') else {
            continue;
        };
        match k.trim() {
            "CPU implementer" => implementer = hex(v),
            "CPU part" => {
                let (Some(i), Some(p)) = (implementer, hex(v)) else {
                    continue;
                };
                let name = core_name(i, p)
                    .map(str::to_string)
                    .unwrap_or_else(|| format!("CPU 0x{i:02x}:0x{p:03x}"));
                match cores.iter_mut().find(|(n, _)| *n == name) {
                    Some((_, c)) => *c += 1,
                    None => cores.push((name, 1)),
                }
            }
            _ => {}
        }
    }
    let hardware = cpuinfo_field(cpuinfo, "Hardware");
    if !cores.is_empty() {
        let mut s = cores
            .iter()
            .map(|(n, c)| format!("{c}x {n}"))
            .collect::<Vec<_>>()
            .join(" + ");
        if let Some(h) = hardware {
            s = format!("{s} ({h})");
        }
        return Some(s);
    }
    model_name
        .or(hardware)
        .or_else(|| cpuinfo_field(cpuinfo, "Processor"))
}

/// The board (device tree) or the PC (DMI) model.
fn board_model() -> Option<String> {
    let read = |p: &str| {
        std::fs::read_to_string(p)
            .ok()
            .map(|s| {
                s.trim_matches(|c: char| c == '\0' || c.is_whitespace())
                    .to_string()
            })
            .filter(|s| !s.is_empty())
    };
    read("/proc/device-tree/model")
        .or_else(|| read("/sys/firmware/devicetree/base/model"))
        .or_else(|| {
            let v = [
                read("/sys/class/dmi/id/sys_vendor"),
                read("/sys/class/dmi/id/product_name"),
            ];
            let s = v.into_iter().flatten().collect::<Vec<_>>().join(" ");
            (!s.is_empty()).then_some(s)
        })
}

#[cfg(target_os = "android")]
mod android {
    /// The phone's maker and model from its properties; the SoC after the cores when the kernel
    /// leaves the `Hardware` line out (newer kernels do; Android 12+ names it in `ro.soc.model`).
    pub fn refine(
        model: Option<String>,
        cpu: Option<String>,
        cpuinfo: &str,
    ) -> (Option<String>, Option<String>) {
        let phone = [
            property("ro.product.manufacturer"),
            property("ro.product.model"),
        ]
        .into_iter()
        .flatten()
        .collect::<Vec<_>>()
        .join(" ");
        let model = if phone.is_empty() { model } else { Some(phone) };
        let soc = property("ro.soc.model").or_else(|| property("ro.board.platform"));
        let cpu = match (soc, cpuinfo.contains("Hardware")) {
            (Some(soc), false) => Some(match cpu {
                Some(c) => format!("{c} ({soc})"),
                None => soc,
            }),
            _ => cpu,
        };
        (model, cpu)
    }

    /// An Android system property (`getprop NAME`), if set.
    pub fn property(name: &str) -> Option<String> {
        let name = std::ffi::CString::new(name).ok()?;
        let mut buf = [0u8; libc::PROP_VALUE_MAX as usize];
        // SAFETY: `buf` holds PROP_VALUE_MAX bytes, the most the call writes (NUL included).
        let n = unsafe { libc::__system_property_get(name.as_ptr(), buf.as_mut_ptr().cast()) };
        let s = std::str::from_utf8(&buf[..(n.max(0) as usize).min(buf.len())]).ok()?;
        let s = s.trim();
        (!s.is_empty()).then(|| s.to_string())
    }
}

/// Pin this thread (and so the threads it starts after, such as the GL driver's) to one CPU:
/// the first this process may use. Returns that CPU. `sched_setaffinity(2)`, in-process, so the
/// figure needs no `taskset` and the report can say which core it ran on.
#[cfg(any(target_os = "linux", target_os = "android"))]
pub fn pin_to_one_cpu() -> std::io::Result<usize> {
    // SAFETY: cpu_set_t is plain bits; the calls get its real size and only read/write it.
    unsafe {
        let mut set: libc::cpu_set_t = std::mem::zeroed();
        let size = std::mem::size_of::<libc::cpu_set_t>();
        if libc::sched_getaffinity(0, size, &mut set) != 0 {
            return Err(std::io::Error::last_os_error());
        }
        let cpu = (0..libc::CPU_SETSIZE as usize)
            .find(|&c| libc::CPU_ISSET(c, &set))
            .ok_or_else(|| std::io::Error::other("no CPU in this process's affinity mask"))?;
        let mut one: libc::cpu_set_t = std::mem::zeroed();
        libc::CPU_SET(cpu, &mut one);
        if libc::sched_setaffinity(0, size, &one) != 0 {
            return Err(std::io::Error::last_os_error());
        }
        Ok(cpu)
    }
}

#[cfg(not(any(target_os = "linux", target_os = "android")))]
pub fn pin_to_one_cpu() -> std::io::Result<usize> {
    Err(std::io::Error::new(
        std::io::ErrorKind::Unsupported,
        "pinning to one CPU needs sched_setaffinity (Linux, Android)",
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    const PI4_64: &str = "processor\t: 0\nBogoMIPS\t: 108.00\nFeatures\t: fp asimd evtstrm crc32 cpuid\n\
CPU implementer\t: 0x41\nCPU architecture: 8\nCPU variant\t: 0x0\nCPU part\t: 0xd08\nCPU revision\t: 3\n\n\
processor\t: 1\nCPU implementer\t: 0x41\nCPU part\t: 0xd08\n\nprocessor\t: 2\nCPU implementer\t: 0x41\n\
CPU part\t: 0xd08\n\nprocessor\t: 3\nCPU implementer\t: 0x41\nCPU part\t: 0xd08\n\n\
Hardware\t: BCM2835\nRevision\t: c03114\nModel\t\t: Raspberry Pi 4 Model B Rev 1.4\n";

    #[test]
    fn cpu_models_of_desktops_boards_and_phones() {
        let x86 =
            "processor\t: 0\nvendor_id\t: GenuineIntel\nmodel name\t: Intel(R) Xeon(R) Processor\n\
processor\t: 1\nmodel name\t: Intel(R) Xeon(R) Processor\n";
        assert_eq!(
            cpu_model(x86).as_deref(),
            Some("Intel(R) Xeon(R) Processor")
        );
        assert_eq!(
            cpu_model(PI4_64).as_deref(),
            Some("4x Cortex-A72 (BCM2835)")
        );
        assert_eq!(
            cpuinfo_field(PI4_64, "Model").as_deref(),
            Some("Raspberry Pi 4 Model B Rev 1.4")
        );
        // Raspberry Pi OS 32-bit on a Pi 3: the generic ARMv7 name gives way to the parts.
        let pi3_32 = "processor\t: 0\nmodel name\t: ARMv7 Processor rev 4 (v7l)\n\
CPU implementer\t: 0x41\nCPU part\t: 0xd03\nprocessor\t: 1\nmodel name\t: ARMv7 Processor rev 4 (v7l)\n\
CPU implementer\t: 0x41\nCPU part\t: 0xd03\n";
        assert_eq!(cpu_model(pi3_32).as_deref(), Some("2x Cortex-A53"));
        // A big.LITTLE phone, with a part this table does not know.
        let phone = "processor\t: 0\nCPU implementer\t: 0x41\nCPU part\t: 0xd05\n\
processor\t: 1\nCPU implementer\t: 0x41\nCPU part\t: 0xd05\nprocessor\t: 2\nCPU implementer\t: 0x41\n\
CPU part\t: 0xd0b\nprocessor\t: 3\nCPU implementer\t: 0x48\nCPU part\t: 0xd40\n";
        assert_eq!(
            cpu_model(phone).as_deref(),
            Some("2x Cortex-A55 + 1x Cortex-A76 + 1x CPU 0x48:0xd40")
        );
        assert_eq!(
            cpu_model("Processor\t: AArch64 Processor rev 4 (aarch64)\n").as_deref(),
            Some("AArch64 Processor rev 4 (aarch64)")
        );
        assert_eq!(cpu_model(""), None);
    }

    #[test]
    fn cpu_lists() {
        assert_eq!(cpu_list_len("0-1"), Some(2));
        assert_eq!(cpu_list_len("0-3,6,8-9"), Some(7));
        assert_eq!(cpu_list_len("5"), Some(1));
        assert_eq!(cpu_list_len("3-1"), None);
        assert_eq!(cpu_list_len("x"), None);
    }

    #[test]
    fn this_machine_is_described() {
        let d = Device::probe();
        assert_eq!(d.os, std::env::consts::OS);
        if cfg!(target_os = "linux") {
            assert!(d.cpus_online.is_some_and(|n| n >= 1), "{d:?}");
            assert!(d.cpu_model.is_some(), "{d:?}");
        }
    }
}
