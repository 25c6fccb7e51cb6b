//! MCAP run logs: [`McapRecorder`] writes them as the run goes, [`read_mcap`]
//! reads them back. The layout is described in the [parent module](super);
//! the per-sample and per-touchdown messages come from the records' field
//! tables ([`crate::record::tables`]).

use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufReader, BufWriter, Read, Seek, Write};
use std::path::Path;

use ::mcap::records::op;
use ::mcap::records::{MessageHeader, Metadata};
use ::mcap::sans_io::{LinearReadEvent, LinearReader, LinearReaderOptions};
use ::mcap::{WriteOptions, Writer};
use icub_dynamics::JOINT_NAMES;
use serde::Serialize;

use super::json::{MessagePlan, read_message};
use super::{
    DEFAULT_FLUSH_INTERVAL_S, LOG_FORMAT_VERSION, LateralSummaryMsg, LogError, Result, RunLog, SummaryMsg,
    TOPIC_EVENTS, TOPIC_LATERAL_SUMMARY, TOPIC_SUMMARY, log_time_ns, schema, schema_name,
};
use crate::record::fields::Table;
use crate::record::tables::{impact_table, sample_table};
use crate::record::{Contact, ImpactEvent, LateralSample, LateralSummary, Recorder, Sample, Summary, Support};

/// A chunk also ends when it grows past this many bytes (uncompressed), whatever the time.
pub const MAX_CHUNK_BYTES: u64 = 8 << 20;

/// Largest record the reader accepts (bytes): a corrupt length field cannot make it allocate more.
pub const READ_RECORD_LIMIT: usize = 256 << 20;

/// Options of an [`McapRecorder`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct McapOptions {
    /// End a chunk and flush the stream whenever a sample reaches the next
    /// multiple of this simulated time (s, > 0). Default 1 ([`DEFAULT_FLUSH_INTERVAL_S`]):
    /// a crash loses at most the current simulated second.
    pub flush_interval_s: f64,
    /// Also write each joint by name in `/joint_state` (`joints.stance_knee.q_rad`, ...),
    /// for plotting by name. Files grow by about a quarter. Default false.
    pub named_joints: bool,
    /// The log's time base: `None` (default) stamps each message with the
    /// simulated time in ns from 0 (viewers then show dates in 1970);
    /// `Some(start)` with `start + round(t_s · 1e9)`, `start` in ns since the
    /// Unix epoch (e.g. the wall clock at the run's start, [`unix_now_ns`]).
    /// Every message keeps its simulated time in its `t_s` field either way.
    pub log_start_unix_ns: Option<u64>,
}

impl Default for McapOptions {
    fn default() -> Self {
        McapOptions { flush_interval_s: DEFAULT_FLUSH_INTERVAL_S, named_joints: false, log_start_unix_ns: None }
    }
}

/// The wall clock now, in ns since the Unix epoch (a log's time base).
pub fn unix_now_ns() -> u64 {
    let since = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).unwrap_or_default();
    u64::try_from(since.as_nanos()).unwrap_or(u64::MAX)
}

/// A record's table, its message plan and the channel of each of its topics.
struct Channels<R> {
    table: Table<R>,
    plan: MessagePlan,
    ids: Vec<u16>,
    /// The record's sequence number (shared by its topics' messages).
    seq: u32,
}

impl<R> Channels<R> {
    /// Adds a schema and a channel per topic of `table` to `w`.
    fn add<W: Write + Seek>(w: &mut Writer<W>, table: Table<R>) -> Result<Self> {
        let mut ids = Vec::with_capacity(table.topics.len());
        for t in &table.topics {
            ids.push(add_channel(w, t.name, t.joint_names)?);
        }
        Ok(Channels { plan: MessagePlan::new(&table), table, ids, seq: 0 })
    }

    /// Writes the record's messages, one per topic, with the record's sequence number.
    fn put<W: Write + Seek>(&mut self, out: &mut Output<W>, r: &R, t: u64, named: bool) -> Result<()> {
        for k in 0..self.ids.len() {
            self.plan.write(&self.table, k, r, named, &mut out.buf);
            out.put_buf(self.ids[k], self.seq, t)?;
        }
        self.seq = self.seq.wrapping_add(1);
        Ok(())
    }
}

/// Adds `topic`'s schema and channel; per-joint topics name their joints in the channel's metadata.
fn add_channel<W: Write + Seek>(w: &mut Writer<W>, topic: &str, joints: Option<&[&str]>) -> Result<u16> {
    let (Some(s), Some(name)) = (schema(topic), schema_name(topic)) else {
        return Err(LogError::UnknownTopic(topic.to_string()));
    };
    let schema_id = w.add_schema(name, "jsonschema", &serde_json::to_vec(&s)?)?;
    let meta = joints.map_or_else(BTreeMap::new, |j| BTreeMap::from([("joint_names".to_string(), j.join(","))]));
    Ok(w.add_channel(schema_id, topic, "json", &meta)?)
}

/// The writer and its message buffer.
struct Output<W: Write + Seek> {
    writer: Option<Writer<W>>,
    buf: Vec<u8>,
    chunk_has_data: bool,
    /// Added to every message's log and publish time (ns): the log's time base.
    start_ns: u64,
}

impl<W: Write + Seek> Output<W> {
    fn writer(&mut self) -> Result<&mut Writer<W>> {
        self.writer.as_mut().ok_or(LogError::Finished("MCAP"))
    }

    /// Writes the buffer as a message on `channel_id`.
    fn put_buf(&mut self, channel_id: u16, sequence: u32, log_time: u64) -> Result<()> {
        let log_time = log_time.saturating_add(self.start_ns);
        let header = MessageHeader { channel_id, sequence, log_time, publish_time: log_time };
        let w = self.writer.as_mut().ok_or(LogError::Finished("MCAP"))?;
        w.write_to_known_channel(&header, &self.buf)?;
        self.chunk_has_data = true;
        Ok(())
    }

    fn put<T: Serialize>(&mut self, channel_id: u16, sequence: u32, log_time: u64, msg: &T) -> Result<()> {
        self.buf.clear();
        serde_json::to_writer(&mut self.buf, msg)?;
        self.put_buf(channel_id, sequence, log_time)
    }

    /// Ends the current chunk and flushes the stream.
    fn flush_chunk(&mut self) -> Result<()> {
        if self.chunk_has_data {
            self.writer()?.flush()?;
            self.chunk_has_data = false;
        }
        Ok(())
    }
}

/// Writes a run to an MCAP stream, incrementally and in constant memory: the
/// writer streams each chunk to `W` and ends it at every whole simulated second
/// (see [`McapOptions`]), flushing `W`; [`Recorder::finish`] adds the
/// `/summary` message and the summary section. Uncompressed (the crate is built
/// without its C compressors). Byte-identical output for identical runs.
///
/// If the run stops without `finish` (a recorder error), dropping the recorder
/// still closes the file as a valid MCAP, without the `/summary` message.
///
/// ```no_run
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// let mut log = icub_sim::io::log::McapRecorder::create("walk.mcap")?;
/// // icub_sim::simulate(&model, &options, &mut gait, &mut controller, q0, qd0, &mut log)?;
/// # Ok(()) }
/// ```
pub struct McapRecorder<W: Write + Seek> {
    out: Output<W>,
    /// The stream, handed back by the writer after `finish`.
    done: Option<W>,
    samples: Channels<Sample>,
    events: Channels<ImpactEvent>,
    summary: u16,
    summary_seq: u32,
    /// The frontal plane's channels and its summary's, added at the first lateral sample.
    lateral: Option<(Channels<LateralSample>, u16)>,
    flush_interval_ns: u64,
    next_flush_ns: u64,
    named_joints: bool,
    last_log_time_ns: u64,
}

impl McapRecorder<BufWriter<File>> {
    /// Creates (or truncates) the file at `path` and writes the MCAP header,
    /// schemas and channels, so an unwritable location fails here, before the
    /// run, with an error naming the path.
    pub fn create(path: impl AsRef<Path>) -> Result<Self> {
        Self::create_with(path, McapOptions::default())
    }

    /// [`Self::create`] with options.
    pub fn create_with(path: impl AsRef<Path>, options: McapOptions) -> Result<Self> {
        let path = path.as_ref();
        let named = |source| LogError::Create { path: path.to_path_buf(), source };
        let file = File::create(path).map_err(named)?;
        McapRecorder::with_options(BufWriter::with_capacity(1 << 16, file), options).map_err(|e| match e {
            LogError::Io(source) => named(source),
            other => other,
        })
    }
}

impl<W: Write + Seek> McapRecorder<W> {
    /// Starts a log on `w` with the default [`McapOptions`].
    pub fn new(w: W) -> Result<Self> {
        Self::with_options(w, McapOptions::default())
    }

    /// Starts a log on `w`: writes the header, the `icub_walk` metadata, the
    /// schemas and the channels, and flushes them.
    pub fn with_options(w: W, opts: McapOptions) -> Result<Self> {
        let interval_s = opts.flush_interval_s;
        if !(interval_s.is_finite() && interval_s * 1e9 >= 1.0) {
            return Err(LogError::FlushInterval(interval_s));
        }
        let options = WriteOptions::new()
            .compression(None)
            .profile("")
            .library(format!("icub-sim {} (mcap-rs)", env!("CARGO_PKG_VERSION")))
            .chunk_size(Some(MAX_CHUNK_BYTES));
        let mut writer = options.create(w)?;
        let metadata = file_metadata(opts.log_start_unix_ns);
        writer.write_metadata(&Metadata { name: "icub_walk".into(), metadata })?;
        let samples = Channels::add(&mut writer, sample_table::<6, Contact>())?;
        let events = Channels::add(&mut writer, impact_table())?;
        let summary = add_channel(&mut writer, TOPIC_SUMMARY, None)?;
        // Put the header, schemas and channels on disk now: a failing device shows before the run.
        writer.flush()?;
        let flush_interval_ns = log_time_ns(interval_s);
        Ok(McapRecorder {
            out: Output {
                writer: Some(writer),
                buf: Vec::with_capacity(1024),
                chunk_has_data: false,
                start_ns: opts.log_start_unix_ns.unwrap_or(0),
            },
            done: None,
            samples,
            events,
            summary,
            summary_seq: 0,
            lateral: None,
            flush_interval_ns,
            next_flush_ns: flush_interval_ns,
            named_joints: opts.named_joints,
            last_log_time_ns: 0,
        })
    }

    /// The stream, once [`Recorder::finish`] has completed the file; `None` before.
    pub fn into_inner(mut self) -> Option<W> {
        self.done.take()
    }

    /// Whether the file has been completed by [`Recorder::finish`].
    pub fn is_finished(&self) -> bool {
        self.done.is_some()
    }

    /// The frontal plane's channels, added to the file the first time they are needed.
    fn lateral_channels(&mut self) -> Result<&mut (Channels<LateralSample>, u16)> {
        if self.lateral.is_none() {
            let w = self.out.writer()?;
            let table = sample_table::<4, Support>();
            let joints = table.topics[0].joint_names;
            let channels = Channels::add(w, table)?;
            let summary = add_channel(w, TOPIC_LATERAL_SUMMARY, joints)?;
            self.lateral = Some((channels, summary));
        }
        Ok(self.lateral.as_mut().expect("added above"))
    }
}

impl<W: Write + Seek> Recorder for McapRecorder<W> {
    fn sample(&mut self, s: &Sample) -> Result<()> {
        let t = log_time_ns(s.t_s);
        self.last_log_time_ns = t;
        if t >= self.next_flush_ns {
            self.out.flush_chunk()?;
            self.next_flush_ns = (t / self.flush_interval_ns + 1).saturating_mul(self.flush_interval_ns);
        }
        self.samples.put(&mut self.out, s, t, self.named_joints)
    }

    fn impact(&mut self, e: &ImpactEvent) -> Result<()> {
        self.events.put(&mut self.out, e, log_time_ns(e.t_s), false)
    }

    fn lateral(&mut self, s: &LateralSample) -> Result<()> {
        let t = log_time_ns(s.t_s);
        self.lateral_channels()?;
        let (channels, _) = self.lateral.as_mut().expect("added by lateral_channels");
        channels.put(&mut self.out, s, t, false)
    }

    fn lateral_finish(&mut self, s: &LateralSummary) -> Result<()> {
        let id = self.lateral_channels()?.1;
        // Stamped at the last lateral sample's time (the summary's own time is not known here).
        self.out.put(id, 0, self.last_log_time_ns, &LateralSummaryMsg::new(s))
    }

    fn finish(&mut self, summary: &Summary) -> Result<()> {
        let seq = self.summary_seq;
        self.out.put(self.summary, seq, log_time_ns(summary.duration_s), &SummaryMsg::new(summary))?;
        self.summary_seq += 1;
        let mut writer = self.out.writer.take().ok_or(LogError::Finished("MCAP"))?;
        writer.finish()?;
        let mut w = writer.into_inner();
        w.flush()?;
        self.done = Some(w);
        Ok(())
    }
}

/// The file's `icub_walk` metadata record: fixed for a time base of 0, so logs
/// stay byte-identical.
fn file_metadata(log_start_unix_ns: Option<u64>) -> BTreeMap<String, String> {
    let time = match log_start_unix_ns {
        None => "log_time = publish_time = simulation time in ns, round(t_s * 1e9)".to_string(),
        Some(start) => format!(
            "log_time = publish_time = log_start_unix_ns + round(t_s * 1e9), log_start_unix_ns = {start} (ns since the Unix epoch); t_s in each message is the simulation time"
        ),
    };
    let mut m = BTreeMap::from([
        ("log_format".into(), "icub-walk run log".into()),
        ("log_format_version".into(), LOG_FORMAT_VERSION.into()),
        ("time".into(), time),
        ("joint_names".into(), JOINT_NAMES.join(",")),
        (
            "frame".into(),
            "world: origin at the first stance ankle, x forward, z up; joints: docs/conventions.md".into(),
        ),
    ]);
    if let Some(start) = log_start_unix_ns {
        m.insert("log_start_unix_ns".into(), start.to_string());
    }
    m
}

// ---------------------------------------------------------------------------
// Reading.

/// One record being put back together from its topics' messages.
struct Assembly<R> {
    table: Table<R>,
    plan: MessagePlan,
    /// The record in progress, its sequence number and the topics read so far.
    pending: Option<(R, u32, usize)>,
    done: Vec<R>,
}

impl<R: Default> Assembly<R> {
    fn new(table: Table<R>) -> Self {
        Assembly { plan: MessagePlan::new(&table), table, pending: None, done: Vec::new() }
    }

    /// The index of `topic` in the record, if it is one of its.
    fn topic(&self, topic: &str) -> Option<usize> {
        self.table.topics.iter().position(|t| t.name == topic)
    }

    /// Takes message `seq` of topic `k`: the first topic starts a record, the
    /// others must follow in order with its sequence number; the last completes it.
    fn add(&mut self, k: usize, seq: u32, data: &[u8]) -> std::result::Result<(), String> {
        let topic = self.table.topics[k].name;
        let first = self.table.topics[0].name;
        let (mut r, read) = match self.pending.take() {
            _ if k == 0 => (R::default(), 0),
            Some((r, s, read)) if s == seq && read == k => (r, read),
            _ => return Err(format!("{topic} message {seq} without the rest of its sample before it (from {first})")),
        };
        read_message(&self.table, &self.plan, k, data, &mut r).map_err(|e| format!("{topic} message {seq}: {e}"))?;
        if read + 1 == self.table.topics.len() {
            self.done.push(r);
        } else {
            self.pending = Some((r, seq, read + 1));
        }
        Ok(())
    }
}

/// Puts messages back together into a [`RunLog`] as they are read.
struct Collector {
    samples: Assembly<Sample>,
    lateral: Assembly<LateralSample>,
    events: Assembly<ImpactEvent>,
    summary: Option<SummaryMsg>,
    lateral_summary: Option<LateralSummaryMsg>,
}

impl Collector {
    fn new() -> Self {
        Collector {
            samples: Assembly::new(sample_table::<6, Contact>()),
            lateral: Assembly::new(sample_table::<4, Support>()),
            events: Assembly::new(impact_table()),
            summary: None,
            lateral_summary: None,
        }
    }

    /// Takes one message; an error says why it cannot be taken.
    fn add(&mut self, topic: &str, seq: u32, data: &[u8]) -> std::result::Result<(), String> {
        let parse = |e: serde_json::Error| format!("{topic} message {seq}: {e}");
        if let Some(k) = self.samples.topic(topic) {
            self.samples.add(k, seq, data)
        } else if let Some(k) = self.lateral.topic(topic) {
            self.lateral.add(k, seq, data)
        } else if topic == TOPIC_EVENTS {
            self.events.add(0, seq, data)
        } else if topic == TOPIC_SUMMARY {
            self.summary = Some(serde_json::from_slice(data).map_err(parse)?);
            Ok(())
        } else if topic == TOPIC_LATERAL_SUMMARY {
            self.lateral_summary = Some(serde_json::from_slice(data).map_err(parse)?);
            Ok(())
        } else {
            Ok(()) // another writer's topic: not ours to interpret
        }
    }

    fn finish(self, problem: Option<String>) -> RunLog {
        let mut log = RunLog {
            samples: self.samples.done,
            lateral: self.lateral.done,
            impacts: self.events.done,
            lateral_summary: self.lateral_summary,
            problem,
            ..RunLog::default()
        };
        if let Some(s) = self.summary {
            log.summary_impact_times_s = s.impact_times_s.clone();
            match s.to_summary(log.impacts.clone()) {
                Some(summary) => log.summary = Some(summary),
                None => {
                    let problem = format!("{TOPIC_SUMMARY}: unknown outcome `{}`", s.outcome.name);
                    log.problem.get_or_insert(problem);
                }
            }
        }
        log
    }
}

/// Reads a log written by [`McapRecorder`] back into samples, impacts and the
/// summary, streaming (memory grows with the run, not the file's chunks).
///
/// Never panics on a damaged file. A file that does not start with the MCAP
/// magic is an error; otherwise reading stops at the first problem (a
/// truncated or corrupt record, a chunk whose CRC fails, a message that does not
/// parse) and returns every complete sample and event before it, with the
/// problem in [`RunLog::problem`]. A file cut by a crash thus gives everything
/// up to its last flush.
pub fn read_mcap(path: impl AsRef<Path>) -> Result<RunLog> {
    let path = path.as_ref();
    let mut file = File::open(path).map_err(|source| LogError::Open { path: path.to_path_buf(), source })?;
    let mut magic = [0u8; 8];
    if file.read_exact(&mut magic).is_err() || magic[..] != *::mcap::MAGIC {
        return Err(LogError::NotMcap { path: path.to_path_buf() });
    }
    file.rewind()?;
    Ok(read_stream(BufReader::with_capacity(1 << 16, file)))
}

/// [`read_mcap`] on any byte source (which must start with the MCAP magic to yield anything).
///
/// Built on the `mcap` crate's sans-io [`LinearReader`] (framing, chunk CRCs, the
/// record-length limit), decoding only the two records a run log needs, Channel and
/// Message, with every length checked against the record: a corrupt length inside a
/// record (e.g. in a Metadata string map, which the crate's own record parser would
/// reserve up front: a 2 GB allocation found by the `mcap_read` fuzzer) cannot make
/// it allocate. Other records are skipped unparsed.
pub fn read_stream(mut source: impl Read) -> RunLog {
    let options = LinearReaderOptions::default()
        .with_prevalidate_chunk_crcs(true)
        .with_validate_data_section_crc(true)
        .with_validate_summary_section_crc(true)
        .with_record_length_limit(READ_RECORD_LIMIT);
    let mut reader = LinearReader::new_with_options(options);
    let mut topics = BTreeMap::<u16, String>::new();
    let mut c = Collector::new();
    let mut problem = None;
    while let Some(event) = reader.next_event() {
        let taken = match event {
            Ok(LinearReadEvent::ReadRequest(need)) => {
                // `Read` says retry on `Interrupted`; notifying zero bytes means the end.
                let read = loop {
                    match source.read(reader.insert(need)) {
                        Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
                        other => break other,
                    }
                };
                match read {
                    Ok(n) => {
                        reader.notify_read(n);
                        Ok(())
                    }
                    Err(e) => Err(format!("reading stopped: {e}")),
                }
            }
            Ok(LinearReadEvent::Record { data, opcode: op::CHANNEL }) => parse_channel(data).map(|(id, topic)| {
                topics.insert(id, topic);
            }),
            Ok(LinearReadEvent::Record { data, opcode: op::MESSAGE }) => {
                parse_message(data).and_then(|(id, seq, body)| match topics.get(&id) {
                    Some(topic) => c.add(topic, seq, body),
                    None => Err(format!("reading stopped: message {seq} on channel {id}, which is not defined")),
                })
            }
            Ok(LinearReadEvent::Record { .. }) => Ok(()),
            Err(e) => Err(format!("reading stopped: {e}")),
        };
        if let Err(p) = taken {
            problem = Some(p);
            break;
        }
    }
    c.finish(problem)
}

/// Little-endian fields of a record body, each read checked against what is left.
struct Fields<'a>(&'a [u8]);

impl<'a> Fields<'a> {
    fn take(&mut self, n: usize, what: &str) -> std::result::Result<&'a [u8], String> {
        if n > self.0.len() {
            return Err(format!("reading stopped: {what}: {n} bytes declared, {} left in the record", self.0.len()));
        }
        let (head, rest) = self.0.split_at(n);
        self.0 = rest;
        Ok(head)
    }
    fn u16(&mut self, what: &str) -> std::result::Result<u16, String> {
        Ok(u16::from_le_bytes(self.take(2, what)?.try_into().expect("2 bytes")))
    }
    fn u32(&mut self, what: &str) -> std::result::Result<u32, String> {
        Ok(u32::from_le_bytes(self.take(4, what)?.try_into().expect("4 bytes")))
    }
}

/// A Channel record's id and topic (MCAP spec: id u16, schema_id u16, topic string, ...).
fn parse_channel(data: &[u8]) -> std::result::Result<(u16, String), String> {
    let mut f = Fields(data);
    let id = f.u16("channel id")?;
    f.u16("channel schema id")?;
    let len = f.u32("channel topic length")? as usize;
    let topic = f.take(len, "channel topic")?;
    let topic = std::str::from_utf8(topic).map_err(|e| format!("reading stopped: channel {id}: topic: {e}"))?;
    Ok((id, topic.to_string()))
}

/// A Message record's channel id, sequence and payload (channel_id u16, sequence u32,
/// log_time u64, publish_time u64, data: the rest).
fn parse_message(data: &[u8]) -> std::result::Result<(u16, u32, &[u8]), String> {
    let mut f = Fields(data);
    let id = f.u16("message channel id")?;
    let seq = f.u32("message sequence")?;
    f.take(16, "message times")?;
    Ok((id, seq, f.0))
}
