//! Units on connections: two Gain FMUs (y = u) in series, their connectors given units in the
//! SSD (`<ssc:Real unit="…"/>`) and the units defined in `<ssd:Units>` (or by the FMU's own
//! UnitDefinitions). m -> mm multiplies by 1000, deg -> rad by pi/180, a LinearTransformation
//! applies after the conversion, s (the FMU's definition) -> ms (the SSD's) converts, m -> s
//! is refused naming both units and the connection.

use harness::execution::{Settings, Simulation};
use harness::manipulator::{Action, Event, EventValue, Scenario};
use harness::observer::MemoryObserver;
use harness::system::System;
use std::path::Path;

const UNITS: &str = r#"<ssd:Units>
    <ssc:Unit name="m"><ssc:BaseUnit m="1"/></ssc:Unit>
    <ssc:Unit name="mm"><ssc:BaseUnit m="1" factor="0.001"/></ssc:Unit>
    <ssc:Unit name="ms"><ssc:BaseUnit s="1" factor="0.001"/></ssc:Unit>
    <ssc:Unit name="deg"><ssc:BaseUnit rad="1" factor="0.017453292519943295"/></ssc:Unit>
    <ssc:Unit name="rad"><ssc:BaseUnit rad="1"/></ssc:Unit>
  </ssd:Units>"#;

/// src.y [from] -> dst.u [to], with an optional LinearTransformation element.
fn ssd(from: &str, to: &str, transformation: &str) -> String {
    format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" version="1.0" name="units">
  <ssd:System name="units">
    <ssd:Elements>
      <ssd:Component name="src" source="fmi2/Gain.fmu">
        <ssd:Connectors><ssd:Connector name="y" kind="output"><ssc:Real unit="{from}"/></ssd:Connector></ssd:Connectors>
      </ssd:Component>
      <ssd:Component name="dst" source="fmi2/Gain.fmu">
        <ssd:Connectors><ssd:Connector name="u" kind="input"><ssc:Real unit="{to}"/></ssd:Connector></ssd:Connectors>
      </ssd:Component>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="src" startConnector="y" endElement="dst" endConnector="u">{transformation}</ssd:Connection>
    </ssd:Connections>
  </ssd:System>
  {UNITS}
</ssd:SystemStructureDescription>"#
    )
}

/// dst.u at the end of a short run with src.u held at 2.5.
fn converted(from: &str, to: &str, transformation: &str) -> Result<f64, String> {
    let dist = Path::new(env!("CARGO_MANIFEST_DIR")).join("../dist");
    let system = System::parse(&ssd(from, to, transformation), Path::new("units.ssd"), &dist).map_err(|e| e.to_string())?;
    let held = Event {
        time: Some(0.0),
        when: None,
        model: "src".into(),
        variable: "u".into(),
        action: Action::Override(EventValue::Number(2.5)),
        index: 1,
    };
    let scenario = Scenario { file: "held.json".into(), events: vec![held], end: None };
    let observe = ["dst.u".to_string()];
    let mut simulation =
        Simulation::new(&system, &Settings::new(0.0, 0.01, 1e-3), Some(&observe), Some(&scenario)).map_err(|e| e.to_string())?;
    let mut record = MemoryObserver::default();
    simulation.run(&mut record, |_, _| {}).map_err(|e| e.to_string())?;
    Ok(*record.series("dst.u").unwrap().last().unwrap())
}

#[test]
fn compatible_units_convert_and_a_transformation_applies_after() {
    assert_eq!(converted("m", "mm", "").unwrap(), 2500.0);
    assert_eq!(converted("mm", "m", "").unwrap(), 2.5 * 0.001);
    assert_eq!(converted("deg", "rad", "").unwrap(), 2.5 * 0.017453292519943295);
    assert_eq!(converted("m", "m", "").unwrap(), 2.5);
    let doubled = r#"<ssc:LinearTransformation factor="2" offset="1"/>"#;
    assert_eq!(converted("m", "mm", doubled).unwrap(), 2.0 * 2500.0 + 1.0);
    // "s" is defined by Gain's own UnitDefinitions, "ms" by the SSD.
    assert_eq!(converted("s", "ms", "").unwrap(), 2500.0);
}

#[test]
fn incompatible_units_are_refused_naming_both_and_the_connection() {
    let err = converted("m", "s", "").unwrap_err();
    assert!(err.contains("units.ssd:13"), "{err}");
    assert!(err.contains("connection from src.y to dst.u: m (m) and s (s) are not of the same quantity"), "{err}");
}

/// TwoMass.x1 [m, the FMU's own unit] -> Gain.u, the connectors' units as given.
fn plant_to_gain(x1_unit: &str, u_unit: &str) -> Result<System, String> {
    let dist = Path::new(env!("CARGO_MANIFEST_DIR")).join("../dist");
    let text = ssd(x1_unit, u_unit, "")
        .replace(r#"<ssd:Component name="src" source="fmi2/Gain.fmu">"#, r#"<ssd:Component name="src" source="fmi2/TwoMass.fmu">"#)
        .replace(r#"<ssd:Connector name="y" kind="output">"#, r#"<ssd:Connector name="x1" kind="output">"#)
        .replace(r#"startConnector="y""#, r#"startConnector="x1""#);
    let system = System::parse(&text, Path::new("plant.ssd"), &dist).map_err(|e| e.to_string())?;
    Simulation::new(&system, &Settings::new(0.0, 0.01, 1e-3), None, None).map_err(|e| e.to_string())?;
    Ok(system)
}

#[test]
fn a_connector_renaming_its_fmus_unit_changes_nothing_unless_the_quantity_differs() {
    // x1 is in m (TwoMass's description): a connector saying mm is a unit of the same quantity,
    // and the values stay the FMU's; one saying ms is refused, naming both.
    assert!(plant_to_gain("mm", "m").is_ok());
    let err = plant_to_gain("ms", "m").unwrap_err();
    assert!(err.contains("the SSD gives src.x1 the unit ms, its FMU m: m (m) and ms (s) are not of the same quantity"), "{err}");
}

/// `ssd(from, to)` with `extra` unit definitions added to `<ssd:Units>`.
fn with_units(from: &str, to: &str, extra: &str) -> String {
    ssd(from, to, "").replace("</ssd:Units>", &format!("{extra}\n  </ssd:Units>"))
}

#[test]
fn one_unit_has_one_definition_and_a_repeated_identical_one_is_fine() {
    let dist = Path::new(env!("CARGO_MANIFEST_DIR")).join("../dist");
    // Repeated as it was (exporters do that): read, and it converts as before.
    let repeated = with_units("m", "mm", r#"<ssc:Unit name="mm"><ssc:BaseUnit m="1" factor="0.001"/></ssc:Unit>"#);
    assert!(System::parse(&repeated, Path::new("units.ssd"), &dist).is_ok());
    // Two that disagree: an error naming both and their lines.
    let contradictory = with_units("m", "mm", r#"<ssc:Unit name="mm"><ssc:BaseUnit m="1" factor="0.01"/></ssc:Unit>"#);
    let err = System::parse(&contradictory, Path::new("units.ssd"), &dist).unwrap_err().to_string();
    assert!(err.contains("units.ssd:22"), "{err}");
    assert!(err.contains(r#"unit "mm" is defined as 0.01 m here and as 0.001 m at line 18"#), "{err}");
}

#[test]
fn an_ssd_that_gives_an_fmus_unit_other_factors_is_refused() {
    // TwoMass defines m as the metre; an SSD that makes "m" a millimetre would turn its m -> mm
    // connection into a factor of 1e6.
    let dist = Path::new(env!("CARGO_MANIFEST_DIR")).join("../dist");
    let text = ssd("m", "mm", "")
        .replace(
            r#"<ssc:Unit name="m"><ssc:BaseUnit m="1"/></ssc:Unit>"#,
            r#"<ssc:Unit name="m"><ssc:BaseUnit m="1" factor="0.001"/></ssc:Unit>"#,
        )
        .replace(r#"<ssd:Component name="src" source="fmi2/Gain.fmu">"#, r#"<ssd:Component name="src" source="fmi2/TwoMass.fmu">"#)
        .replace(r#"<ssd:Connector name="y" kind="output">"#, r#"<ssd:Connector name="x1" kind="output">"#)
        .replace(r#"startConnector="y""#, r#"startConnector="x1""#);
    let system = System::parse(&text, Path::new("plant.ssd"), &dist).unwrap();
    let err = Simulation::new(&system, &Settings::new(0.0, 0.01, 1e-3), None, None).map(drop).unwrap_err().to_string();
    assert!(err.contains(r#"the SSD defines unit "m" as 0.001 m, but src's FMU"#) && err.contains("defines it as m"), "{err}");
}
