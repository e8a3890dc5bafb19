$schema: "https://json-schema.org/draft/2020-12/schema"
description: >-
  The reading space (data/readings.yaml): the paper's ambiguities as axes of plausible readings.
  The first value of every axis is the default reading. pdnstudy.readings.validate_readings checks
  what a schema cannot (unique ids, no two axes setting the same key, the first value equal to
  the default config, every override giving a valid config).
type: object
additionalProperties: false
required: [version, axes, checks]
$defs:
  slug: {type: string, pattern: "^[A-Za-z0-9][A-Za-z0-9_]*$"}
  value:
    type: object
    additionalProperties: false
    required: [id, text, reason, set]
    properties:
      id: {$ref: "#/$defs/slug"}
      text: {enum: [states, allows, contradicts],
             description: "what the axis's quote does with this value; contradicts: a misreport hypothesis"}
      reason: {type: string, minLength: 10, description: "one line: why this reading is plausible"}
      set: {type: object, minProperties: 1, description: "partial config merged over the default"}
      moot: {type: array, uniqueItems: true, items: {$ref: "#/$defs/slug"},
             description: "axes without effect under this value (set back to their default)"}
properties:
  version: {const: 2}
  axes:
    type: array
    minItems: 1
    items:
      type: object
      additionalProperties: false
      required: [id, what, paper, values]
      properties:
        id: {$ref: "#/$defs/slug"}
        what: {type: string, minLength: 5}
        paper:
          type: object
          additionalProperties: false
          required: [section, quote, says]
          properties:
            section: {type: string, minLength: 1}
            quote: {type: string, minLength: 5, description: "a short quote of the passage"}
            says: {enum: [states, ambiguous, silent]}
        values: {type: array, minItems: 2, items: {$ref: "#/$defs/value"}}
  checks:
    type: array
    items:
      type: object
      additionalProperties: false
      required: [id, what, kind, claims]
      properties:
        id: {$ref: "#/$defs/slug"}
        what: {type: string, minLength: 5}
        kind: {enum: [width, ratio], description: "width: claims[1] - claims[0]; ratio: claims[0] / claims[1]"}
        claims: {type: array, items: {$ref: "#/$defs/slug"}, minItems: 2, maxItems: 2}
        implies:
          type: object
          additionalProperties: false
          required: [axis, value, why]
          description: "the axis value the paper's own number pins analytically (the readings page compares the fit)"
          properties:
            axis: {$ref: "#/$defs/slug"}
            value: {$ref: "#/$defs/slug"}
            why: {type: string, minLength: 10}
