// The settings form, built from the render settings schema the server serves
// (GET /api/v1/schema/render-settings = api/render_settings.schema.json): one labelled
// field per property, its range or choices from the schema, and validation messages
// from the same minimum/maximum/enum/type.

// The fields an artist touches first; everything else goes under "More settings".
const MAIN = ['width', 'height', 'camera', 'passes', 'timeLimit', 'targetError', 'photons', 'k', 'photonMap', 'estimator'];
const LABELS = {
  width: 'Width (px)', height: 'Height (px)', camera: 'Camera index', passes: 'Passes', timeLimit: 'Time limit (s)',
  targetError: 'Target error', photons: 'Photons per pass', k: 'k (photons per estimate)', photonMap: 'Photon grid builder',
  estimator: 'Estimator', maxDepth: 'Max depth', exposure: 'PNG exposure (stops)', toneCurve: 'PNG tone curve',
  seed: 'Seed', radius: 'Radius', alpha: 'Alpha', finalGather: 'Final-gather rays', coneFilter: 'Cone filter',
  causticMap: 'Caustic map', emissionGuide: 'Emission guide', cameraConnections: 'Camera connections', photonBounces: 'Photon bounces', gridCell: 'Grid cell',
  eyeSamplesPerMap: 'Eye samples per photon map',
};

// Quality presets: what they set; the schema still bounds every value.
export const PRESETS = {
  preview: { width: 160, height: 120, passes: 8, photons: 'auto', k: 16 },
  draft: { width: 320, height: 240, passes: 32, photons: 'auto', k: 32 },
  final: { width: 640, height: 480, passes: 256, photons: 'auto', k: 32 },
};
// Always sent, so the job (and its curl command) says what it renders.
const ALWAYS = ['width', 'height', 'passes', 'photons'];

// A count that may also be "auto" (photons, causticPhotons): the schema's
// type ["integer", "string"] with the pattern ^auto$.
function countOrAuto(prop) {
  return Array.isArray(prop.type) && prop.type.includes('integer') && prop.pattern === '^auto$';
}

export function validate(name, prop, raw) {
  const label = LABELS[name] || name;
  if (prop.type === 'boolean') return { value: Boolean(raw) };
  if (countOrAuto(prop)) {
    if (String(raw).trim() === 'auto') return { value: 'auto' };
    prop = { ...prop, type: 'integer' };
    const r = validate(name, prop, raw);
    return r.error ? { error: `${r.error}, or auto` } : r;
  }
  if (prop.enum) {
    return prop.enum.includes(raw) ? { value: raw } : { error: `${label} must be one of ${prop.enum.join(', ')}` };
  }
  // A free text setting (environment: a colour or a file name); empty is its default.
  if (prop.type === 'string') {
    const text = String(raw ?? '');
    if (prop.maxLength !== undefined && text.length > prop.maxLength)
      return { error: `${label} must be at most ${prop.maxLength} characters` };
    return { value: text };
  }
  if (raw === '' || raw === null || raw === undefined) return { error: `${label} is required` };
  const value = Number(raw);
  const range = `between ${prop.minimum} and ${prop.maximum}`;
  if (!Number.isFinite(value)) return { error: `${label} must be a number ${range}` };
  if (prop.type === 'integer' && !Number.isInteger(value)) return { error: `${label} must be a whole number ${range}` };
  if (prop.minimum !== undefined && value < prop.minimum) return { error: `${label} must be at least ${prop.minimum}` };
  if (prop.maximum !== undefined && value > prop.maximum) return { error: `${label} must be at most ${prop.maximum}` };
  return { value };
}

export class SettingsForm {
  constructor(container, schema) {
    this.schema = schema;
    this.props = schema.properties || {};
    this.inputs = new Map();
    this.container = container;
    container.replaceChildren();

    const preset = document.createElement('div');
    preset.className = 'field';
    preset.innerHTML =
      '<label for="set-preset">Quality preset</label><select id="set-preset">' +
      Object.keys(PRESETS).map((p) => `<option value="${p}">${p}</option>`).join('') +
      '<option value="custom">custom</option></select>';
    container.append(preset);
    this.preset = preset.querySelector('select');
    this.preset.value = 'draft';
    this.preset.addEventListener('change', () => this.applyPreset(this.preset.value));

    const main = document.createElement('div');
    main.className = 'grid';
    const more = document.createElement('details');
    more.innerHTML = '<summary>More settings</summary>';
    const moreGrid = document.createElement('div');
    moreGrid.className = 'grid';
    more.append(moreGrid);
    for (const name of MAIN) if (this.props[name]) main.append(this.field(name, this.props[name]));
    // A list setting (renderPasses) has no field yet: the form leaves it to its default.
    for (const [name, prop] of Object.entries(this.props))
      if (!MAIN.includes(name) && prop.type !== 'array') moreGrid.append(this.field(name, prop));
    container.append(main, more);
    this.applyPreset('draft');
  }

  field(name, prop) {
    const id = `set-${name}`;
    const wrap = document.createElement('div');
    wrap.className = 'field';
    const label = document.createElement('label');
    label.htmlFor = id;
    label.textContent = LABELS[name] || name;
    let input;
    if (prop.enum) {
      input = document.createElement('select');
      for (const v of prop.enum) input.append(new Option(v, v));
    } else {
      input = document.createElement('input');
      if (prop.type === 'boolean') input.type = 'checkbox';
      else if (prop.type === 'string') {
        input.type = 'text';
        if (prop.maxLength !== undefined) input.maxLength = prop.maxLength;
      } else if (countOrAuto(prop)) {
        input.type = 'text';
        input.inputMode = 'numeric';
        input.placeholder = 'auto or a count';
      } else {
        input.type = 'number';
        if (prop.minimum !== undefined) input.min = prop.minimum;
        if (prop.maximum !== undefined) input.max = prop.maximum;
        input.step = prop.type === 'integer' ? '1' : 'any';
        input.inputMode = prop.type === 'integer' ? 'numeric' : 'decimal';
      }
    }
    input.id = id;
    input.name = name;
    const hint = document.createElement('small');
    hint.id = `${id}-hint`;
    hint.textContent = prop.description || '';
    const error = document.createElement('small');
    error.id = `${id}-error`;
    error.className = 'error';
    error.setAttribute('aria-live', 'polite');
    input.setAttribute('aria-describedby', `${hint.id} ${error.id}`);
    input.title = prop.description || '';
    this.set(input, prop, prop.default);
    input.addEventListener('input', () => {
      this.check(name);
      if (name in PRESETS.draft) this.preset.value = 'custom';
    });
    input.addEventListener('change', () => this.check(name));
    this.inputs.set(name, { input, error, prop });
    if (prop.type === 'boolean') wrap.append(input, label, hint, error);
    else wrap.append(label, input, hint, error);
    return wrap;
  }

  set(input, prop, value) {
    if (prop.type === 'boolean') input.checked = Boolean(value);
    else input.value = value === undefined || value === null ? '' : String(value);
  }

  raw(entry) {
    return entry.prop.type === 'boolean' ? entry.input.checked : entry.input.value;
  }

  check(name) {
    const entry = this.inputs.get(name);
    const r = validate(name, entry.prop, this.raw(entry));
    entry.error.textContent = r.error || '';
    entry.input.setAttribute('aria-invalid', r.error ? 'true' : 'false');
    entry.input.setCustomValidity(r.error || '');
    return r;
  }

  applyPreset(name) {
    const values = PRESETS[name];
    if (!values) return;
    for (const [k, v] of Object.entries(values)) {
      const entry = this.inputs.get(k);
      if (entry) {
        this.set(entry.input, entry.prop, v);
        this.check(k);
      }
    }
  }

  // Loads a job's settings (re-run).
  load(settings) {
    for (const [name, entry] of this.inputs) {
      this.set(entry.input, entry.prop, name in settings ? settings[name] : entry.prop.default);
      this.check(name);
    }
    this.preset.value = 'custom';
  }

  // {settings} or {errors: [message], first: input}; only values other than the
  // schema's defaults are sent, plus ALWAYS.
  values() {
    const settings = {};
    const errors = [];
    let first = null;
    for (const [name, entry] of this.inputs) {
      const r = this.check(name);
      if (r.error) {
        errors.push(r.error);
        first = first || entry.input;
      } else if (ALWAYS.includes(name) || r.value !== entry.prop.default) settings[name] = r.value;
    }
    return errors.length ? { errors, first } : { settings };
  }
}
