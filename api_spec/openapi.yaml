openapi: 3.1.0
info:
  title: rewardaudit
  version: 0.1.0
  license:
    name: Apache-2.0
    identifier: Apache-2.0
  summary: Audit and rank RL reward functions with MCTS, train the winner, serve the results.
  description: |
    HTTP/JSON service of `rewardaudit serve` (docs/service.md). All bodies are JSON unless stated.
    Errors are `{"error": {"code", "message", "field"?, "line"?, "col"?, "request_id"}}`
    with the status from one mapping (docs/service.md): 400 bad JSON, bad query or DSL
    error; 401 missing/wrong token; 404 unknown id or route; 405 wrong method; 409 wrong
    state or name taken; 413 body too large; 422 invalid config or over a cap (the
    `field` names it); 429 queue full (with `Retry-After`); 500 internal; 503 shutting down.
    When the server has a token (`--token` or env `RA_TOKEN`), every mutating route
    (marked with the bearer security requirement) needs `Authorization: Bearer <token>`.
    When it has a read token (`--read-token` or env `RA_READ_TOKEN`), every other route but
    /healthz, / and /assets/{name} needs `Authorization: Bearer` with the read or the write
    token too (401). Without any token, a request whose Host is not a loopback address,
    localhost or the bound address gets 403 on every route but those three (DNS rebinding;
    docs/service.md, "Auth").
    Every response carries `X-Request-Id` (the request's own, when it sent a sane one).
servers:
  - url: http://127.0.0.1:8080
components:
  securitySchemes:
    bearer:
      type: http
      scheme: bearer
  parameters:
    Id:
      name: id
      in: path
      required: true
      schema: {type: string}
    Limit:
      name: limit
      in: query
      description: Page size, 1..200 (default 50).
      schema: {type: integer, minimum: 1, maximum: 200}
    PageToken:
      name: page_token
      in: query
      description: The `next_page_token` of the previous page.
      schema: {type: string}
  responses:
    BadRequest:
      description: Bad JSON, bad query parameter, or a DSL error (with line and col).
      content:
        application/json:
          schema: {$ref: '#/components/schemas/ErrorBody'}
          example: {error: {code: dsl_error, message: "expected an expression, found end of input", field: source, line: 1, col: 4, request_id: 5e7d2d5d-2}}
    Unauthorized:
      description: The route needs the bearer token.
      content:
        application/json:
          schema: {$ref: '#/components/schemas/ErrorBody'}
          example: {error: {code: unauthorized, message: "this route needs 'Authorization: Bearer <token>' with the server's token", request_id: 5e7d2d5d-9}}
    ReadUnauthorized:
      description: The server has a read token (`--read-token`) and the request did not carry it (or the write token).
      headers:
        WWW-Authenticate:
          schema: {type: string}
          description: Bearer realm="rewardaudit"
      content:
        application/json:
          schema: {$ref: '#/components/schemas/ErrorBody'}
          example: {error: {code: unauthorized, message: "this server's reads need 'Authorization: Bearer <token>' with its read token (or its write token)", request_id: 5e7d2d5d-10}}
    HostForbidden:
      description: The server has no token and the Host header names another host (a DNS-rebinding page).
      content:
        application/json:
          schema: {$ref: '#/components/schemas/ErrorBody'}
          example: {error: {code: forbidden, message: "the Host header 'evil.example:8080' does not name this server; without a token, requests are answered only for 127.0.0.1, localhost or the bound address (a DNS-rebinding page names another host)", request_id: 5e7d2d5d-11}}
    NotFound:
      description: Unknown id.
      content:
        application/json:
          schema: {$ref: '#/components/schemas/ErrorBody'}
          example: {error: {code: not_found, message: "job 'job_0123456789abcdef' does not exist", request_id: 5e7d2d5d-3}}
    Conflict:
      description: The resource's state does not allow the operation.
      content:
        application/json:
          schema: {$ref: '#/components/schemas/ErrorBody'}
          example: {error: {code: job_finished, message: "job 'job_0123456789abcdef' already succeeded", request_id: 5e7d2d5d-4}}
    TooLarge:
      description: The body is over the server's limit (`--max-body`, default 1 MiB).
      content:
        application/json:
          schema: {$ref: '#/components/schemas/ErrorBody'}
          example: {error: {code: payload_too_large, message: "the request body is over this server's limit of 1048576 bytes", request_id: 5e7d2d5d-6}}
    Invalid:
      description: Invalid config, unknown key or a value over a cap; `field` names it.
      content:
        application/json:
          schema: {$ref: '#/components/schemas/ErrorBody'}
          example: {error: {code: over_limit, message: "tracks.count: 5000 is over this server's cap of 1000", field: tracks.count, request_id: 5e7d2d5d-7}}
    QueueFull:
      description: Too many queued jobs; retry after `Retry-After` seconds.
      headers:
        Retry-After:
          schema: {type: integer}
      content:
        application/json:
          schema: {$ref: '#/components/schemas/ErrorBody'}
          example: {error: {code: queue_full, message: "the job queue is full (100 queued); retry later", request_id: 5e7d2d5d-8}}
    Unavailable:
      description: Shutting down, or a capability this build lacks.
      content:
        application/json:
          schema: {$ref: '#/components/schemas/ErrorBody'}
          example: {error: {code: shutting_down, message: "the server is shutting down; retry on its successor", request_id: 5e7d2d5d-10}}
  schemas:
    ErrorBody:
      type: object
      required: [error]
      properties:
        error:
          type: object
          required: [code, message]
          properties:
            code: {type: string}
            message: {type: string}
            field: {type: string, description: "Dotted path of the offending field (\"rewards[0].source\", \"mcts.iterations\")."}
            line: {type: integer, description: "DSL errors, 1-based."}
            col: {type: integer, description: "DSL errors, 1-based byte column."}
            request_id: {type: string}
    Interval:
      type: array
      description: "[lo, hi]; null for an unbounded end."
      items: {type: [number, "null"]}
    RewardCheck:
      type: object
      required: [params, variables, audit]
      properties:
        params:
          type: array
          items:
            type: object
            required: [name, value]
            properties:
              name: {type: string}
              value: {type: number}
              range: {$ref: '#/components/schemas/Interval'}
              line: {type: integer}
              col: {type: integer}
        variables: {type: array, items: {type: string}}
        nodes: {type: integer}
        instructions: {type: integer}
        audit:
          type: object
          required: [range, in_lane, off_track, depends_on, warnings]
          properties:
            range: {$ref: '#/components/schemas/Interval'}
            in_lane: {$ref: '#/components/schemas/Interval'}
            off_track: {$ref: '#/components/schemas/Interval'}
            depends_on: {type: array, items: {type: string}}
            in_lane_depends_on: {type: array, items: {type: string}}
            warnings:
              type: array
              items:
                type: object
                required: [code, message]
                properties:
                  code: {type: string, enum: [leaving-pays, negative-living, constant-in-lane, unused-param, unused-let, non-finite]}
                  message: {type: string}
                  line: {type: integer}
                  col: {type: integer}
    ValidateResult:
      allOf:
        - {$ref: '#/components/schemas/RewardCheck'}
      type: object
      required: [ok, params, variables, audit, overrides]
      properties:
        ok: {type: boolean}
        overrides: {type: object}
    RewardInput:
      type: object
      required: [name, source]
      properties:
        name: {type: string, maxLength: 64}
        source: {type: string, description: The DSL text (≤ 16 KiB).}
        params: {type: object, description: "Parameter overrides, name → number, inside the declared ranges.", additionalProperties: {type: number}}
    Reward:
      type: object
      required: [id, name, source, params, created_at, spec]
      properties:
        id: {type: string}
        name: {type: string}
        source: {type: string}
        params: {type: object}
        created_at: {type: string, format: date-time}
        spec: {$ref: '#/components/schemas/RewardCheck'}
        links: {type: object}
    RewardList:
      type: object
      required: [rewards, next_page_token]
      properties:
        rewards: {type: array, items: {$ref: '#/components/schemas/Reward'}}
        next_page_token: {type: [string, "null"]}
    JobRequest:
      type: object
      required: [kind]
      description: |
        Keys other than those below are refused (422 naming them). Defaults are filled in
        and the complete config is stored with the job; an identical config of a succeeded
        job is answered with that job (200, `cached: true`) unless `force: true`.
        Caps: tracks.count ≤ 1000, rewards ≤ 16, mcts.iterations ≤ 20000, mcts.depth ≤ 1000,
        env.max_steps ≤ 10000, dqn.steps ≤ 2000000, tune.budget ≤ 500, mpc tracks ≤ 100,
        compare.tracks ≤ 200, compare.transitions ≤ 200000, compare.bootstrap ≤ 2000.
      properties:
        kind: {type: string, enum: [rank, train, mpc, tune, gate, study, compare]}
        candidate:
          description: "gate only: the changed reward, a stored reward id or an inline spec."
          oneOf:
            - {type: string}
            - {$ref: '#/components/schemas/RewardInput'}
        baseline:
          description: "gate only: the reward it replaces (may be the same as the candidate)."
          oneOf:
            - {type: string}
            - {$ref: '#/components/schemas/RewardInput'}
        rules: {$ref: '#/components/schemas/GateRules'}
        rewards:
          type: array
          description: Stored reward ids or inline specs. rank 1..16, train 1, tune 1, study 2..16 (the predictive-validity study 2..64), compare 2..16, mpc 0..16 (the first is the objective of mpc.objective "reward").
          items:
            oneOf:
              - {type: string}
              - {$ref: '#/components/schemas/RewardInput'}
        from_job: {type: string, description: "train only: a succeeded rank job; its winner is trained."}
        env: {$ref: '#/components/schemas/EnvConfig', description: Environment config (docs/environment.md); every field optional.}
        mcts: {$ref: '#/components/schemas/MctsConfig'}
        ladder: {$ref: '#/components/schemas/LadderRequest'}
        dqn: {$ref: '#/components/schemas/DqnConfig', description: "train: DQN config (docs/dqn.md)."}
        mpc: {$ref: '#/components/schemas/MpcConfig', description: "mpc: mode, horizon, objective, weights, solver options (docs/references.md, docs/config.md)."}
        tune: {type: object, description: "tune: budget, algorithm (bobyqa | direct-l)."}
        study:
          description: "study: the ranking-agreement study across difficulty ladders (StudyConfig), or with kind \"predictive-validity\" the predictive-validity study (PredictiveStudyConfig; docs/config.md, docs/learnability.md); the only key of a study job besides rewards."
          oneOf:
            - {$ref: '#/components/schemas/StudyConfig'}
            - {$ref: '#/components/schemas/PredictiveStudyConfig'}
        compare: {$ref: '#/components/schemas/CompareJobOptions'}
        analysis: {type: boolean, default: true, description: "rank: with two candidates or more, also compare them (docs/analysis.md) into result.analysis and the distance.svg artifact; false skips it (and is then part of the config)."}
        learnability: {type: boolean, default: false, description: "rank (with or without a ladder), gate and the ladder study (study jobs without study.kind; the predictive-validity study refuses it): also measure each ranked candidate's learnability (docs/learnability.md) into its row's learnability and the result's predicted_learner_order, learner_order_rule and learnability_config, as rank --learnability does (a ladder study: into its results.json's learnability object); true is then part of the config."}
        tracks: {$ref: '#/components/schemas/Tracks', description: "Evaluation tracks; the default count and the cap depend on the kind (docs/config.md)."}
        adaptive: {type: boolean, default: false, description: "rank: successive elimination on paired differences."}
        adaptive_round: {type: integer, minimum: 2, maximum: 10000, default: 10, description: "rank: episodes per candidate per adaptive round."}
        adaptive_verify: {type: boolean, default: false, description: "rank (with adaptive): also run the skipped episodes and report whether the fixed-N order is the same (result.adaptive.verify)."}
        references: {type: boolean, default: true, description: "rank: also run hold and pure pursuit."}
        force: {type: boolean, description: Run again even if an identical job succeeded.}
        notify:
          type: object
          description: |
            Any kind. When the job ends the server POSTs its summary (event job.finished; for
            gate jobs also verdict and reasons) to `url`, signed `X-Rewardaudit-Signature:
            sha256=<hex HMAC-SHA256 of the body under the server's --webhook-secret>`, retried
            with exponential backoff on non-2xx or transport errors. Not part of the config or
            the cache key; on a cache hit the finished job is notified at once. A host outside
            the server's --webhook-allow list (or any host when the list is empty) is a 422
            naming notify.url, and nothing is queued.
          required: [url]
          additionalProperties: false
          properties:
            url: {type: string, format: uri, maxLength: 2048}
    Job:
      type: object
      required: [id, kind, state, progress, eta_s, created_at, started_at, finished_at, attempts, cancel_requested, pinned, links]
      properties:
        id: {type: string}
        kind: {type: string, enum: [rank, train, mpc, tune, gate, study, compare, test]}
        state: {type: string, enum: [queued, running, succeeded, failed, cancelled]}
        progress: {type: number, minimum: 0, maximum: 1}
        eta_s: {type: [number, "null"], description: Estimated seconds left while running.}
        created_at: {type: string, format: date-time}
        started_at: {type: [string, "null"], format: date-time}
        finished_at: {type: [string, "null"], format: date-time}
        attempts: {type: integer, description: Times a worker claimed it (2 after a crash and re-run).}
        crashes: {type: integer, description: 'Attempts that ended without an outcome (worker crash, lost lease, server restart); at max_attempts the job fails with "crashed N times: <cause>".'}
        cancel_requested: {type: boolean}
        pinned: {type: boolean, description: "Kept by retention (GC and DELETE refuse it) until unpinned: POST and DELETE /v1/jobs/{id}/pin."}
        config: {type: object, description: The normalised config (absent in listings).}
        result:
          description: "rank: a RankResult (ranking, failed, references, adaptive, config, wall_s, candidate_cpu_s, sim_steps, ladder); train: reward, training, evaluation, model; mpc: tracks; tune: best, trace, …; gate: verdict, reasons, rules, candidate, baseline, ranking, config; study: the study's results.json (the ladder study: config, speed_ladder, budget_ladder, rollouts, compute; the predictive-validity study: study, config, rewards, raw, columns, learner_order_rule); compare: a CompareResult (absent in listings)."
          anyOf:
            - {$ref: '#/components/schemas/RankResult'}
            - {$ref: '#/components/schemas/CompareResult'}
            - {type: object, description: "The other kinds' results."}
            - {type: "null"}
        error: {type: [object, "null"], description: "{code, message, field?} of a failed or cancelled job (absent in listings)."}
        cached: {type: boolean, description: Present and true when answered from an identical succeeded job.}
        links: {type: object}
    GateRules:
      type: object
      description: |
        gate only. Every rule is optional; absent or {} means {not_worse: {level: 0.95}}.
        not_worse fails only when the paired test on per-seed steps (candidate − baseline)
        separates them with the candidate below, or, where steps tie (not separated), the
        paired test on per-seed mean |d| separates them with the candidate above.
        Unknown rules and thresholds out of range are 422 naming `rules.<rule>`.
      additionalProperties: false
      properties:
        not_worse:
          oneOf:
            - {type: boolean}
            - type: object
              additionalProperties: false
              properties:
                level: {type: number, minimum: 0.5, maximum: 0.999, description: "Two-sided confidence of the paired tests (default 0.95)."}
        min_success_rate: {type: number, minimum: 0, maximum: 1}
        max_mean_abs_d: {type: number, minimum: 0, maximum: 100, description: "Metres."}
        min_mpc_fraction: {type: number, minimum: 0, maximum: 1, description: "Candidate return over the MPC reference return, mean over tracks; solves the MPC bound (tracks ≤ 100)."}
        forbid_warnings:
          type: array
          items: {type: string, enum: [leaving-pays, negative-living, constant-in-lane, unused-param, unused-let, non-finite]}
        equivalent_passes: {type: boolean, description: "A candidate the analysis proves equivalent to the baseline (docs/analysis.md) passes without ranking; the ranking's rules are skipped for it, the static ones still apply. Alone, it keeps the default not_worse for candidates not certified."}
        min_bank_tau: {type: number, minimum: -1, maximum: 1, description: "The candidate's Kendall tau on the trajectory bank (the gate's tracks) against survival then RMS |d|, mean over tracks."}
    GateRuleOutcome:
      type: object
      required: [rule, passed, figure, value, ci, ci_level, threshold, message]
      properties:
        rule: {type: string, enum: [equivalent_passes, not_worse, min_success_rate, max_mean_abs_d, min_mpc_fraction, forbid_warnings, min_bank_tau]}
        passed: {type: boolean}
        figure: {type: string, description: "What was measured, in words."}
        value: {type: [number, "null"]}
        ci: {type: [array, "null"], items: {type: number}, description: "[lo, hi] of the figure."}
        ci_level: {type: [number, "null"]}
        threshold: {type: string}
        message: {type: string, description: "One line naming the figure, its CI and the threshold; the reason when failed."}
    Verdict:
      type: object
      required: [job_id, state, verdict, links]
      properties:
        job_id: {type: string}
        state: {type: string, enum: [queued, running, succeeded]}
        verdict: {type: [string, "null"], enum: [pass, fail, null]}
        progress: {type: number}
        reasons: {type: array, items: {type: string}, description: "One per failed rule."}
        rules: {type: array, items: {$ref: '#/components/schemas/GateRuleOutcome'}}
        candidate: {type: string}
        baseline: {type: string}
        links: {type: object}
    WebhookList:
      type: object
      required: [job_id, webhooks]
      properties:
        job_id: {type: string}
        webhooks:
          type: array
          items:
            type: object
            required: [id, url, state, attempts, last_status, last_error, created_at, updated_at, delivered_at]
            properties:
              id: {type: string}
              url: {type: string}
              state: {type: string, enum: [pending, delivered, failed]}
              attempts: {type: integer, description: POSTs made so far.}
              last_status: {type: [integer, "null"], description: HTTP status of the last attempt (null before any answer).}
              last_error: {type: [string, "null"], description: "Transport error of the last attempt (refused, timeout)."}
              created_at: {type: string, format: date-time}
              updated_at: {type: string, format: date-time}
              delivered_at: {type: [string, "null"], format: date-time}
    EnvConfig:
      type: object
      additionalProperties: false
      description: "The lane-keeping environment (docs/environment.md). Every field optional; unknown keys are refused. Generated from the field table in sim/env_config.cc (docs/config.md)."
      properties:
        speed: {type: number, exclusiveMinimum: 0, maximum: 100, default: 10.0, description: "constant longitudinal speed v, m/s"}
        lf: {type: number, exclusiveMinimum: 0, default: 1.2, description: "centre of mass to front axle, m"}
        lr: {type: number, exclusiveMinimum: 0, default: 1.6, description: "centre of mass to rear axle, m"}
        dt: {type: number, exclusiveMinimum: 0, default: 0.1, description: "control and integration step, s"}
        delta_max: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1.5, default: 0.5, description: "steering clamp |δ| ≤ delta_max, rad"}
        steer_step: {type: number, exclusiveMinimum: 0, default: 0.1, description: "magnitude of the ± steering increment per action, rad"}
        lane_half_width: {type: number, exclusiveMinimum: 0, default: 1.5, description: "w: the largest allowed |d| of the centre of mass, m"}
        max_steps: {type: integer, minimum: 1, maximum: 100000, default: 1000, description: "truncation limit, steps"}
        lookahead: {type: number, exclusiveMinimum: 0, default: 5.0, description: "spacing Δ_look of the 8 lookahead points, m"}
        kappa_max: {type: number, exclusiveMinimum: 0, default: 0.03333333333333333, description: "largest |curvature| of a segment, 1/m"}
        segment_min: {type: number, exclusiveMinimum: 0, default: 30.0, description: "shortest constant-curvature segment, m"}
        segment_max: {type: number, exclusiveMinimum: 0, default: 120.0, description: "longest constant-curvature segment, m; ≥ segment_min"}
        ramp: {type: number, exclusiveMinimum: 0, default: 20.0, description: "clothoid length for a curvature change of kappa_max, m"}
        straight_prob: {type: number, minimum: 0, maximum: 1, default: 0.25, description: "probability that a segment is straight"}
        heading_limit: {type: number, exclusiveMinimum: 0, maximum: 1.4, default: 1.05, description: "|track heading| beyond which the generator turns back, rad"}
        sample_spacing: {type: number, exclusiveMinimum: 0, maximum: 5, default: 0.5, description: "centerline sample spacing, m"}
        start_offset_max: {type: number, minimum: 0, default: 0.5, description: "|d₀| bound of the seeded start, m; < lane_half_width"}
        start_heading_max: {type: number, minimum: 0, default: 0.1, description: "|ψ₀| bound of the seeded start, rad"}
    MctsConfig:
      type: object
      additionalProperties: false
      description: "rank/tune/gate: the UCT planner (docs/mcts.md). Every field optional; unknown keys are refused. Generated from the field table in mcts/mcts_config.cc (docs/config.md); the service caps iterations at 20000."
      properties:
        iterations: {type: integer, minimum: 1, maximum: 100000, default: 200, description: "K, search iterations per decision."}
        c: {type: number, minimum: 0, maximum: 1000, default: 0.7071, description: "Exploration constant."}
        depth: {type: integer, minimum: 1, maximum: 1000, default: 30, description: "H, planning horizon from the decision, steps."}
        gamma: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.99, description: "Discount."}
        seed: {type: integer, minimum: 0, default: 0, description: "Rollout RNG seed, mixed with each track seed."}
        normalize: {type: boolean, default: true, description: "Rescale backed-up returns by the tree's running min/max (false is the paper's setting)."}
        reuse: {type: boolean, default: false, description: "Keep the played child's subtree for the next decision (default: a fresh tree per decision)."}
        rollout: {type: string, enum: [random, hold, pure_pursuit, greedy], default: random, description: "The policy that plays out a leaf (random is the paper's)."}
        budget: {type: string, enum: [iterations, sim_steps], default: iterations, description: "What bounds a decision's search."}
        sim_steps: {type: integer, minimum: 1, maximum: 10000000, default: 6000, description: "Simulator steps per decision when budget is sim_steps (checked only then)."}
        decision_budget: {type: string, enum: [fixed, adaptive], default: adaptive, description: "adaptive (the default): a decision stops once its action is clear (docs/mcts.md); fixed: every decision spends K iterations (the paper's). A sim_steps budget without a decision_budget is fixed."}
        min_iterations: {type: integer, minimum: 1, maximum: 100000, default: 20, description: "Adaptive budget: no decision stops before this many iterations (checked only then)."}
        stop_confidence: {type: number, exclusiveMinimum: 0.5, exclusiveMaximum: 1, default: 0.95, description: "Adaptive budget: confidence at which the played action's mean must exceed every rival's."}
        stable_iterations: {type: integer, minimum: 1, maximum: 100000, default: 20, description: "Adaptive budget: a decision also stops once its most visited action, with twice any rival's visits, has not changed for this many iterations."}
        indifference: {type: number, minimum: 0, maximum: 0.5, default: 0.05, description: "Adaptive budget: a decision also stops once no rival's mean exceeds the played action's by this share of the tree's value range (at stop_confidence; 0 turns the rule off)."}
    DqnConfig:
      type: object
      additionalProperties: false
      description: "train: the DQN run (docs/dqn.md). Every field optional; unknown keys are refused. Generated from the field table in dqn/dqn_config.cc (docs/config.md); the service caps steps at 2000000."
      properties:
        hidden: {type: array, minItems: 1, maxItems: 8, items: {type: integer, minimum: 1, maximum: 1024}, default: [64, 64], description: "hidden layer widths"}
        observe_steering: {type: boolean, default: false, description: "append the steering angle δ to the 10 observations"}
        frame_stack: {type: integer, minimum: 1, maximum: 8, default: 1, description: "frames the network sees, oldest first"}
        lr: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.0005, description: "Adam learning rate"}
        adam_beta1: {type: number, minimum: 0, maximum: 0.999999, default: 0.9, description: "Adam first-moment decay"}
        adam_beta2: {type: number, minimum: 0, maximum: 0.999999, default: 0.999, description: "Adam second-moment decay"}
        adam_eps: {type: number, exclusiveMinimum: 0, maximum: 1, default: 1.0e-08, description: "Adam denominator epsilon"}
        huber_delta: {type: number, exclusiveMinimum: 0, maximum: 1000000, default: 1.0, description: "TD error where the loss turns from quadratic to linear"}
        max_grad_norm: {type: number, minimum: 0, maximum: 1000000000, default: 10.0, description: "global gradient L2-norm clip; 0 = off"}
        gamma: {type: number, minimum: 0, maximum: 0.9999, default: 0.99, description: "discount per step"}
        double_dqn: {type: boolean, default: false, description: "double-DQN target"}
        replay_capacity: {type: integer, minimum: 1, maximum: 2000000, default: 100000, description: "uniform replay ring, transitions; × frame_stack ≤ 2000000"}
        batch_size: {type: integer, minimum: 1, maximum: 4096, default: 64, description: "transitions per update"}
        learning_starts: {type: integer, minimum: 0, maximum: 5000000, default: 1000, description: "environment steps before the first update"}
        train_every: {type: integer, minimum: 1, maximum: 1000000, default: 1, description: "environment steps between updates"}
        target_update_every: {type: integer, minimum: 1, maximum: 5000000, default: 1000, description: "environment steps between target-network syncs"}
        tau: {type: number, exclusiveMinimum: 0, maximum: 1, default: 1.0, description: "sync blend; 1 = hard copy"}
        epsilon_start: {type: number, minimum: 0, maximum: 1, default: 1.0, description: "ε at the first step"}
        epsilon_end: {type: number, minimum: 0, maximum: 1, default: 0.05, description: "ε after the decay"}
        epsilon_fraction: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.4, description: "fraction of steps over which ε falls linearly"}
        steps: {type: integer, minimum: 1, maximum: 5000000, default: 200000, description: "environment steps of training"}
        seed: {type: integer, minimum: 0, default: 0, description: "everything random derives from it"}
        curve_every: {type: integer, minimum: 1, maximum: 1000000, default: 1000, description: "updates per loss / mean-Q / ε curve point"}
        env: {$ref: '#/components/schemas/EnvConfig', description: "the training environment (errors name env.<field>)"}
    MpcConfig:
      type: object
      additionalProperties: false
      description: "mpc: the MPC reference (docs/references.md). Every field optional; unknown keys are refused. Generated from the field table in baselines/mpc_config.cc (docs/config.md)."
      properties:
        mode: {type: string, enum: [full, receding], default: full, description: "full: one NLP over the episode; receding: a horizon-H NLP every step"}
        horizon: {type: integer, minimum: 1, maximum: 500, default: 40, description: "H, steps (receding only)"}
        objective: {type: string, enum: [tracking, reward], default: tracking, description: "tracking, or maximise the first reward (smoothed)"}
        w_d: {type: number, minimum: 0, maximum: 1000000, default: 1.0, description: "tracking weight on d², 1/m²"}
        w_psi: {type: number, minimum: 0, maximum: 1000000, default: 1.0, description: "tracking weight on ψ², 1/rad²"}
        w_ddelta: {type: number, minimum: 0, maximum: 1000000, default: 0.0, description: "weight on Δδ², 1/rad²"}
        reward_scale: {type: number, minimum: 1.0e-06, maximum: 1000000, default: 1.0, description: "reward objective: minimise −scale·Σ r"}
        smooth_epsilon: {type: number, minimum: 1.0e-09, maximum: 1, default: 0.05, description: "smoothing of abs/min/max/clamp/sign"}
        lane_margin: {type: number, minimum: 0, maximum: 1, default: 0.01, description: "kept from the lane edge by the NLP, m"}
        quantize: {type: boolean, default: false, description: "receding: drive the nearest discrete action"}
        max_iterations: {type: integer, minimum: 1, maximum: 10000, default: 3000, description: "Ipopt max_iter per NLP"}
        time_limit_s: {type: number, minimum: 0.001, maximum: 600, default: 60.0, description: "per NLP, CPU and wall clock, s"}
        tolerance: {type: number, minimum: 1.0e-12, maximum: 0.01, default: 1.0e-08, description: "Ipopt tol"}
        exact_hessian: {type: boolean, default: true, description: "false: L-BFGS"}
        anchor_rounds: {type: integer, minimum: 0, maximum: 10, default: 3, description: "re-solves after re-anchoring the lane model (full)"}
        anchor_tolerance: {type: number, minimum: 0.1, maximum: 10, default: 1.0, description: "drift from the anchor before a re-solve, m"}
    Tracks:
      type: object
      additionalProperties: false
      description: "The tracks seed … seed + count − 1 (sim/tracks_json.cc). The default count and the cap depend on the kind (rank 100, gate 20, tune 5 from seed 1000000, mpc 1; docs/config.md)."
      properties:
        seed: {type: integer, minimum: 0, default: 0, description: "first track seed"}
        count: {type: integer, minimum: 1, default: 100, description: "number of tracks"}
    LadderRequest:
      type: object
      additionalProperties: false
      required: [axis, levels]
      description: |
        rank: sweep one axis over levels; every level ranks on the same tracks. levels: 2..8
        values, strictly increasing for speed (m/s, > 0) and iterations (integers, each under
        the iterations cap), strictly decreasing for lane_half_width (m, > 0). Errors name
        `ladder.axis` / `ladder.levels`. Generated from mcts/ladder_config.cc (docs/config.md).
      properties:
        axis: {type: string, enum: [speed, iterations, lane_half_width]}
        levels: {type: array, minItems: 2, maxItems: 8, items: {type: number}}
        early_stop: {type: boolean, default: true, description: "Skip harder levels for a candidate that clearly failed one (Wilson 95 % upper bound of its success rate < 0.5)."}
    StudyConfig:
      type: object
      additionalProperties: false
      required: [speed_ladder]
      description: |
        study: MCTS speed and iterations ladders against DQN agents trained at every level
        (experiments/ranking_agreement/ladder_study.h). Errors name `study.<field>`.
        Generated from experiments/ranking_agreement/ladder_study_config.cc (docs/config.md).
      properties:
        speed_ladder: {$ref: '#/components/schemas/LadderRequest'}
        budget_ladder: {$ref: '#/components/schemas/LadderRequest'}
        dqn_checkpoints: {type: array, minItems: 2, items: {type: integer, minimum: 1000}, default: [25000, 50000, 100000, 200000]}
        budget_speed: {type: number, exclusiveMinimum: 0, maximum: 100, default: 10.0}
        tracks: {$ref: '#/components/schemas/Tracks'}
        dqn_steps: {type: integer, minimum: 1000, maximum: 5000000, default: 200000}
        train_seeds: {type: integer, minimum: 2, maximum: 20, default: 5}
        variant: {type: string, enum: [spec, steering], default: steering}
        frame_stack: {type: integer, minimum: 1, maximum: 8, default: 1}
        rollouts: {type: array, minItems: 1, maxItems: 4, items: {type: string, enum: [random, hold, pure_pursuit, greedy]}, default: [random]}
        iterations: {type: integer, minimum: 1, maximum: 20000, default: 200}
        max_steps: {type: integer, minimum: 1, maximum: 10000, default: 1000}
        bootstrap: {type: integer, minimum: 100, maximum: 100000, default: 1000}
    PredictiveStudyConfig:
      type: object
      additionalProperties: false
      required: [kind]
      description: |
        study with kind "predictive-validity": how well the planner, the learnability axis, the
        combined rule and a training probe predict trained DQN agents
        (experiments/predictive_validity/predictive_study.h, docs/learnability.md). Errors name
        `study.<field>`. Generated from experiments/predictive_validity/predictive_config.cc
        (docs/config.md).
      properties:
        kind: {type: string, enum: [predictive-validity]}
        speeds: {type: array, minItems: 2, maxItems: 8, items: {type: number}, default: [10.0, 30.0, 50.0]}
        tracks: {$ref: '#/components/schemas/Tracks'}
        dqn_steps: {type: integer, minimum: 2000, maximum: 5000000, default: 40000}
        train_seeds: {type: integer, minimum: 1, maximum: 20, default: 3}
        probe_fraction: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.05}
        paper_agent: {type: boolean, default: true}
        paper_speed: {type: number, exclusiveMinimum: 0, maximum: 100, default: 10.0}
        paper_frame_stack: {type: integer, minimum: 1, maximum: 8, default: 4}
        iterations: {type: integer, minimum: 1, maximum: 20000, default: 200}
        depth: {type: integer, minimum: 1, maximum: 1000, default: 30}
        gamma: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.99}
        rollout: {type: string, enum: [random, hold, pure_pursuit, greedy], default: random}
        learnability: {$ref: '#/components/schemas/LearnabilityConfig'}
        max_steps: {type: integer, minimum: 1, maximum: 10000, default: 1000}
        bootstrap: {type: integer, minimum: 100, maximum: 100000, default: 1000}
    LearnabilityConfig:
      type: object
      additionalProperties: false
      description: |
        The learnability measurement (learnability/learnability_config.h, docs/learnability.md).
        Generated from learnability/learnability_config.cc.
      properties:
        tracks: {type: integer, minimum: 1, maximum: 100, default: 10}
        planner_states: {type: integer, minimum: 0, maximum: 64, default: 8}
        random_states: {type: integer, minimum: 0, maximum: 64, default: 8}
        prefix_steps: {type: integer, minimum: 1, maximum: 1000, default: 64}
        rollouts: {type: integer, minimum: 2, maximum: 64, default: 8}
        max_k: {type: integer, minimum: 1, maximum: 8, default: 4}
        threshold: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.95}
        optimal_z: {type: number, minimum: 0, maximum: 10, default: 1.96}
        seed: {type: integer, default: 0}
        bootstrap_resamples: {type: integer, minimum: 1, maximum: 100000, default: 1000}
    RankRow:
      type: object
      required: [name, mean_steps, ci95, median_steps, success_rate, mean_abs_d, episodes, sim_steps]
      description: One candidate's (or reference policy's) evaluation over the job's tracks.
      properties:
        name: {type: string}
        rank: {type: integer, description: "1-based place (ranking rows only)."}
        mean_steps: {type: number, description: Mean steps before leaving the lane.}
        ci95: {$ref: '#/components/schemas/Interval'}
        median_steps: {type: number}
        success_rate: {type: number, description: Share of tracks driven to max_steps.}
        mean_abs_d: {type: number, description: "Mean |d|, m (the tie-break)."}
        mean_abs_psi: {type: number}
        mean_return: {type: [number, "null"]}
        episodes: {type: integer}
        sim_steps: {type: integer}
        wall_s: {type: number}
        separated_from_next: {type: boolean, description: The paired test on steps separates this row from the next.}
        abs_d_separated_from_next: {type: boolean, description: "The |d| tie-break separates this row from the next (shown as 'NOT separated (|d| is)' when steps do not)."}
        settled_early: {type: boolean}
        learnability: {$ref: '#/components/schemas/Learnability'}
    Learnability:
      type: object
      required: [effective_horizon, effective_horizon_above_max_k, effective_horizon_ci95, greedy_fraction, chance_fraction, action_gap, states, tracks, sim_steps, cpu_s]
      description: "A ranked candidate's learnability (docs/learnability.md), in ranking rows of a rank job that asked for \"learnability\": true."
      properties:
        effective_horizon: {type: integer, minimum: 1, description: "Smallest lookahead depth k whose greedy choice is optimal on at least the threshold's share of states; max_k + 1 when none is."}
        effective_horizon_above_max_k: {type: boolean, description: No depth up to max_k reached the threshold.}
        effective_horizon_ci95: {type: array, minItems: 2, maxItems: 2, items: {type: integer}, description: "[lo, hi], percentile bootstrap over tracks (same encoding as effective_horizon)."}
        greedy_fraction: {type: object, additionalProperties: {type: number, minimum: 0, maximum: 1}, description: "Lookahead depth k (\"1\", \"2\", \"4\", …) → share of states solved."}
        chance_fraction: {type: number, minimum: 0, maximum: 1, description: The share a uniformly random action would solve.}
        action_gap: {type: number, description: "Median over states of the random policy's gap between the two best actions over its standard error."}
        states: {type: integer}
        tracks: {type: integer}
        sim_steps: {type: integer}
        cpu_s: {type: number}
    FailedCandidate:
      type: object
      required: [name, error]
      description: A candidate whose reward was not finite; it is left out of the ranking.
      properties:
        name: {type: string}
        error:
          type: object
          required: [code, message, track_seed, step, decision_step, reward, vars]
          properties:
            code: {type: string, enum: [non_finite_reward]}
            message: {type: string}
            track_seed: {type: integer}
            step: {type: integer, description: The simulated step whose reward was not finite.}
            decision_step: {type: integer, description: The episode step the search started from.}
            reward: {type: [number, string], description: "The value, or \"nan\", \"inf\", \"-inf\"."}
            vars: {type: object, description: "The reward's variables at that step, name → number."}
    LadderLevelRow:
      oneOf:
        - allOf:
            - {$ref: '#/components/schemas/RankRow'}
          type: object
          required: [level]
          properties:
            level: {type: number}
        - type: object
          required: [level, skipped]
          description: Not run after the candidate clearly failed an easier level.
          properties:
            level: {type: number}
            skipped: {type: boolean, enum: [true]}
    LadderResult:
      type: object
      required: [axis, levels, early_stop, candidates, order, separated_from_next, clearly_failed_bound, pass_success_rate, episodes_run, episodes_full_grid, sim_steps]
      description: "The ladder's outcome; the result's usual fields are then the easiest level's ranking. Plot: ladder.svg."
      properties:
        axis: {type: string, enum: [speed, iterations, lane_half_width]}
        levels: {type: array, items: {type: number}}
        early_stop: {type: boolean}
        candidates:
          type: array
          description: In ladder order, best first.
          items:
            type: object
            required: [name, auc, auc_ci95, auc_is_upper_bound, hardest_passed, stopped_after, levels]
            properties:
              name: {type: string}
              auc: {type: number, description: "Mean normalised steps over the levels (area under steps/max_steps vs level), in [0, 1]."}
              auc_ci95: {$ref: '#/components/schemas/Interval'}
              auc_is_upper_bound: {type: boolean, description: "Levels were skipped and carry the last measured steps forward."}
              hardest_passed: {type: [number, "null"], description: "Hardest level with success rate ≥ pass_success_rate."}
              stopped_after: {type: [number, "null"], description: The level it clearly failed (early stop).}
              levels: {type: array, items: {$ref: '#/components/schemas/LadderLevelRow'}}
        order: {type: array, items: {type: string}}
        separated_from_next: {type: array, items: {type: boolean}, description: "The paired bootstrap CI of the area difference to the next excludes 0."}
        clearly_failed_bound: {type: number}
        pass_success_rate: {type: number}
        episodes_run: {type: integer}
        episodes_full_grid: {type: integer}
        sim_steps: {type: integer}
    RankResult:
      type: object
      required: [ranking, failed, references, adaptive, config, wall_s, candidate_cpu_s, sim_steps]
      description: The result of a rank job (mcts::ToJson(RankReport)).
      properties:
        ranking: {type: array, items: {$ref: '#/components/schemas/RankRow'}}
        failed: {type: array, items: {$ref: '#/components/schemas/FailedCandidate'}}
        references: {type: array, items: {$ref: '#/components/schemas/RankRow'}}
        adaptive: {type: object}
        config: {type: object, description: The complete ranking config (with its ladder).}
        wall_s: {type: number}
        candidate_cpu_s: {type: number, description: CPU seconds of the candidates' episodes.}
        sim_steps: {type: integer}
        planning: {type: object, description: "Search iterations spent (decision_budget, iterations, decisions, iterations_fixed_budget, fraction_of_fixed)."}
        ladder: {$ref: '#/components/schemas/LadderResult'}
        analysis: {$ref: '#/components/schemas/RankAnalysis'}
        predicted_learner_order: {type: array, items: {type: string}, description: "With \"learnability\": true: the ranked names in the order learner_order_rule predicts trained agents reach (docs/learnability.md)."}
        learner_order_rule: {type: string, description: "With \"learnability\": true: the rule behind predicted_learner_order, in words."}
        learnability_config: {type: object, description: "With \"learnability\": true: the learnability measurement's config (tracks, planner_states, random_states, prefix_steps, rollouts, max_k, threshold, optimal_z, seed, bootstrap_resamples)."}
    RankAnalysis:
      type: object
      description: |
        A rank job of two candidates or more (unless its request says "analysis": false):
        the comparison of docs/analysis.md on the ranking's environment, discount and first
        tracks (at most 5; 5000 transitions, 100 bootstrap resamples), summarised; a compare
        job gives the whole comparison. The heatmap is the job's distance.svg artifact.
        `skipped` instead names why a candidate could not be analysed.
      properties:
        rewards: {type: array, items: {type: string}, description: "Candidate names, the order of the matrix and of bank_tau."}
        classes: {type: array, items: {type: array, items: {type: string}}, description: "Equivalence classes: rewards certified to order every trajectory alike."}
        equivalent:
          type: array
          items:
            type: object
            required: [a, b, kind, reason]
            properties:
              a: {type: string}
              b: {type: string}
              kind: {type: string}
              reason: {type: string}
        distance:
          type: object
          required: [matrix, ci95]
          properties:
            matrix: {type: array, items: {type: array, items: {type: number}}, description: "DARD-canonicalised, STARC-normalised distance in [0, 1]."}
            ci95:
              type: object
              required: [lo, hi]
              properties:
                lo: {type: array, items: {type: array, items: {type: number}}}
                hi: {type: array, items: {type: array, items: {type: number}}}
        bank_tau: {type: array, items: {type: [number, "null"]}, description: "Kendall tau of each reward's returns against the task metric on the trajectory bank."}
        options: {type: object, description: "tracks, seed, transitions, bootstrap, gamma (and mpc when true) of the comparison."}
        skipped: {type: string}
    CompareJobOptions:
      type: object
      additionalProperties: false
      description: |
        compare jobs only (the other keys of a compare job are rewards and env; env.max_steps
        up to the jobs' cap). Caps in GET /v1/limits compare.job; errors name compare.<field>.
      properties:
        tracks: {type: integer, minimum: 1, maximum: 200, description: "Bank and coverage tracks (default 10)."}
        seed: {type: integer, minimum: 0, description: "First track seed (default 0)."}
        transitions: {type: integer, minimum: 1, maximum: 200000, description: "Distance: sampled transitions (default 10000)."}
        bootstrap: {type: integer, minimum: 0, maximum: 2000, description: "Distance: bootstrap resamples (default 200)."}
        gamma: {type: number, exclusiveMinimum: 0, maximum: 1, description: "Discount of returns (default 0.99)."}
        mpc: {type: boolean, description: "Add the MPC optimum (one Ipopt tracking solve per track) to the trajectory bank; tracks ≤ 20 then (default false)."}
    JobList:
      type: object
      required: [jobs, next_page_token]
      properties:
        jobs: {type: array, items: {$ref: '#/components/schemas/Job'}}
        next_page_token: {type: [string, "null"]}
    Artifact:
      type: object
      required: [id, name, kind, content_type, size, created_at, href]
      properties:
        id: {type: string}
        name: {type: string}
        kind: {type: string, enum: [model, trajectory, tree, report, curve]}
        content_type: {type: string}
        size: {type: integer}
        created_at: {type: string, format: date-time}
        href: {type: string}
    ArtifactList:
      type: object
      required: [job_id, artifacts]
      properties:
        job_id: {type: string}
        artifacts: {type: array, items: {$ref: '#/components/schemas/Artifact'}}
    ActRequest:
      type: object
      required: [obs]
      properties:
        obs: {type: array, items: {type: number}, minItems: 10, maxItems: 88, description: "The model's whole input: frame_stack frames (1-8, docs/dqn.md), oldest first, each [|d|, psi, psi*1 … psi*8], then the steering angle delta for a model trained with observe_steering. A one-frame model takes 10 (11) numbers, a frame_stack 4 model 40 (44); the service keeps no history between calls."}
    ActResult:
      type: object
      required: [q, action, model_id]
      properties:
        q: {type: array, items: {type: number}, description: "Q-values of actions 0:+0.1, 1:hold, 2:-0.1 rad."}
        action: {type: integer, minimum: 0, maximum: 2}
        model_id: {type: string}
    Health:
      type: object
      required: [status, version, store]
      properties:
        status: {type: string, enum: [ok, degraded, shutting_down]}
        version: {type: string}
        store:
          type: object
          required: [backend, schema_version, ok]
          properties:
            backend: {type: string}
            schema_version: {type: integer}
            ok: {type: boolean}
            size_bytes: {type: integer, description: "Bytes the store occupies (SQLite: the file's pages; PostgreSQL: its tables); absent when the store did not answer."}
            last_gc: {type: [string, "null"], format: date-time, description: "The last GC pass on this store (rewardaudit gc or the server's --retention-interval); null: never."}
        kinds: {type: array, items: {type: string}}
        workers: {type: integer}
        executor:
          type: object
          description: Where jobs run (mode process or thread) and, for worker processes, each one's pid, state (running, idle, down), job and crash streak.
        auth: {type: boolean}
        read_auth: {type: boolean, description: "Reads need the read token (serve --read-token)."}
    Worker:
      type: object
      required: [id, host, pid, state, concurrency, running, load, last_heartbeat]
      properties:
        id: {type: string, description: "Stable worker id (--worker-id; default <host>-<pid>)."}
        host: {type: string}
        pid: {type: integer}
        state: {type: string, enum: [running, draining]}
        concurrency: {type: integer, description: Jobs it runs at once.}
        running: {type: integer, description: Jobs it runs now.}
        load: {type: number, description: running / concurrency.}
        load_avg_1m: {type: number, description: "The host's 1-minute load average."}
        started_at: {type: string, format: date-time}
        last_heartbeat: {type: string, format: date-time}
        heartbeat_age_s: {type: number, description: "Seconds since the last heartbeat, by the store's clock."}
    WorkerList:
      type: object
      required: [workers, count]
      properties:
        workers: {type: array, items: {$ref: '#/components/schemas/Worker'}}
        count: {type: integer}
        slots: {type: integer, description: Sum of the workers' concurrency.}
        running: {type: integer}
        live_within_s: {type: number}
        store: {type: string, enum: [sqlite, postgresql]}
    Limits:
      type: object
      required: [jobs, http, queue]
      properties:
        jobs: {type: object, additionalProperties: {type: number}}
        http: {type: object, additionalProperties: {type: number}}
        queue: {type: object, additionalProperties: {type: number}}
        compare:
          type: object
          description: "Caps of POST /v1/compare (rewards, tracks, transitions, bootstrap, env_max_steps) and, under job, of compare jobs."
          properties:
            rewards: {type: number}
            tracks: {type: number}
            transitions: {type: number}
            bootstrap: {type: number}
            env_max_steps: {type: number}
            mpc_tracks: {type: number, description: "Tracks when the bank holds the MPC optimum."}
            job: {type: object, additionalProperties: {type: number}}
    CompareRequest:
      type: object
      required: [rewards]
      additionalProperties: false
      properties:
        rewards:
          type: array
          minItems: 2
          maxItems: 8
          items:
            oneOf:
              - {type: string, description: "A stored reward id (rwd_...); its parameter overrides apply."}
              - type: object
                required: [source]
                additionalProperties: false
                properties:
                  name: {type: string}
                  source: {type: string, description: "Spec text; may end in a `shaping GAMMA : POTENTIAL` line (docs/analysis.md)."}
        tracks: {type: integer, minimum: 1, maximum: 20, description: "Bank and coverage tracks (default 5)."}
        seed: {type: integer, minimum: 0, description: "First track seed (default 0)."}
        transitions: {type: integer, minimum: 1, maximum: 20000, description: "Distance: sampled transitions (default 5000)."}
        bootstrap: {type: integer, minimum: 0, maximum: 500, description: "Distance: bootstrap resamples (default 100)."}
        gamma: {type: number, exclusiveMinimum: 0, maximum: 1, description: "Discount of returns (default 0.99, the planner's)."}
        mpc: {type: boolean, description: "Add the MPC optimum (one Ipopt tracking solve per track, about half a CPU-second each) to the trajectory bank; at most limits.compare.mpc_tracks tracks (default false)."}
        env: {type: object, description: "Environment config (env.max_steps <= 2000)."}
    CompareResult:
      type: object
      required: [rewards, pairs, classes, gamma, tracks]
      properties:
        gamma: {type: number}
        tracks: {type: integer}
        rewards:
          type: array
          items:
            type: object
            required: [name, canonical_key, class]
            properties:
              name: {type: string}
              canonical_key: {type: string, description: "Shared by rewards the certificates make equivalent."}
              class: {type: string, description: "Name of the first member of its equivalence class."}
              bank_tau: {type: number}
              bank_tau_per_track: {type: array, items: {type: number}}
              first_inversion: {type: [string, "null"]}
              inversions: {type: array, items: {type: object}}
        pairs:
          type: array
          items:
            type: object
            required: [a, b, verdict, kind, reason]
            properties:
              a: {type: string}
              b: {type: string}
              verdict: {type: string, enum: [equivalent, not_equivalent, unknown]}
              kind: {type: string}
              reason: {type: string}
              scale: {type: number}
              counterexample: {type: object, description: "Two complete episodes (track seed, actions, returns under a and b) whose order the rewards disagree on; replayed."}
              distance: {type: object, properties: {value: {type: number}, ci95: {type: array, items: {type: number}}}}
        classes: {type: array, items: {type: array, items: {type: string}}}
        distance: {type: object, description: "matrix, ci95_lo, ci95_hi, transitions, coverage_states, cpu_s, coverage_cpu_s, method."}
        bank:
          type: object
          description: "The trajectory bank's entries in order; with mpc, the MPC solve's status per track and its Ipopt CPU time."
          properties:
            entries: {type: array, items: {type: string}}
            mpc: {type: boolean}
            mpc_status: {type: array, items: {type: string}}
            mpc_solve_s: {type: [number, "null"]}
        probes: {type: integer}
        seconds: {type: object, additionalProperties: {type: [number, "null"]}}
paths:
  /:
    get:
      operationId: getDashboard
      summary: The dashboard page (HTML, CSS and JavaScript embedded in the binary).
      security: []  # public: no token needed
      responses:
        '200':
          description: The page.
          content:
            text/html:
              schema: {type: string}
  /assets/{name}:
    parameters:
      - {name: name, in: path, required: true, description: "app.js or style.css.", schema: {type: string}}
    get:
      operationId: getDashboardAsset
      summary: The dashboard's script and stylesheet.
      security: []  # public: no token needed
      responses:
        '200':
          description: The asset.
          content:
            text/javascript:
              schema: {type: string}
            text/css:
              schema: {type: string}
        '404': {$ref: '#/components/responses/NotFound'}
  /v1/jobs/{id}/plots/{name}.svg:
    parameters:
      - {$ref: '#/components/parameters/Id'}
      - {name: name, in: path, required: true, description: "ranking, trajectories, tree, ladder (rank jobs; ladder only with a ladder, else 404 no_ladder); curve (train jobs); mpc (mpc jobs).", schema: {type: string}}
      - {name: seed, in: query, required: false, description: "Track seed (trajectories, tree, mpc); must be one of the job's tracks.", schema: {type: integer}}
      - {name: step, in: query, required: false, description: "Decision step of the tree plot.", schema: {type: integer}}
      - {name: candidate, in: query, required: false, description: "Candidate whose tree is drawn (default: the winner).", schema: {type: string}}
    get:
      operationId: getJobPlot
      summary: A plot of a finished job, rendered as SVG by the server.
      security: []  # no write token; the read token when the server has one (401)
      responses:
        '401': {$ref: '#/components/responses/ReadUnauthorized'}
        '403': {$ref: '#/components/responses/HostForbidden'}
        '200':
          description: The plot (800×500).
          content:
            image/svg+xml:
              schema: {type: string}
        '400': {$ref: '#/components/responses/BadRequest'}
        '404': {$ref: '#/components/responses/NotFound'}
        '409': {$ref: '#/components/responses/Conflict'}
        '422': {$ref: '#/components/responses/Invalid'}
        '429':
          description: "This client (by address, without a token) asked for more search replays (tree at a new step, trajectories of another seed) than --plot-replay-budget allows per minute; retry after Retry-After seconds or send the token."
          headers:
            Retry-After:
              schema: {type: integer}
          content:
            application/json:
              schema: {$ref: '#/components/schemas/ErrorBody'}
              example: {error: {code: plot_rate_limited, message: "this client asked for more plot replays (re-running the search) than this server allows per minute without a token; retry after Retry-After seconds or send the token", request_id: 5e7d2d5d-13}}
        '503': {$ref: '#/components/responses/Unavailable'}
  /healthz:
    get:
      operationId: health
      summary: Liveness and store health.
      security: []  # public: no token needed
      responses:
        '200':
          description: Serving.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Health'}
              example: {status: ok, version: 0.1.0, store: {backend: sqlite, schema_version: 7, ok: true, size_bytes: 1355776, last_gc: null}, kinds: [gate, mpc, rank, train, tune], workers: 1, auth: false}
        '503': {$ref: '#/components/responses/Unavailable'}
  /v1/limits:
    get:
      operationId: limits
      summary: The caps a request is checked against (per field, estimated totals, HTTP bounds).
      security: []  # no write token; the read token when the server has one (401)
      description: |
        jobs - per-field caps and the totals estimated from a job's whole config at submission
        (simulator steps, DQN multiply-adds, track samples, replay bytes; 422 over_limit naming
        the field beyond them); http - body, head and header bounds, timeouts and JSON depth;
        queue - queued jobs before 429 and the longest ?wait=.
      responses:
        '401': {$ref: '#/components/responses/ReadUnauthorized'}
        '403': {$ref: '#/components/responses/HostForbidden'}
        '200':
          description: The caps.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Limits'}
              example: {jobs: {tracks_count: 1000, rewards_per_job: 16, study_rewards_per_job: 64, mcts_iterations: 20000, mcts_depth: 1000, env_max_steps: 10000, dqn_steps: 2000000, tune_budget: 500, sim_steps_per_job: 5.0e10, train_work_per_job: 2.0e12, study_work_per_job: 1.0e14, track_points: 4000000, replay_bytes: 1073741824, artifact_bytes: 268435456}, http: {max_body_bytes: 1048576, max_head_bytes: 16384, max_headers: 100, head_timeout_s: 5, body_timeout_s: 30, max_connections: 4096, max_client_connections: 256, max_json_depth: 64}, queue: {max_queued: 100, max_wait_s: 60}}
  /v1/workers:
    get:
      operationId: listWorkers
      summary: Live worker processes on any host (host, load, last heartbeat).
      security: []  # no write token; the read token when the server has one (401)
      description: |
        Every `rewardaudit worker` process — spawned by `serve --workers N` or started on
        another host against the same PostgreSQL store (docs/scale-out.md) — renews its row
        every heartbeat and removes it when it stops; rows not renewed within live_within_s
        are left out. load is running / concurrency; load_avg_1m is the host's.
      responses:
        '401': {$ref: '#/components/responses/ReadUnauthorized'}
        '403': {$ref: '#/components/responses/HostForbidden'}
        '200':
          description: The live workers, by host.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/WorkerList'}
              example: {workers: [{id: node7-4711, host: node7, pid: 4711, state: running, concurrency: 2, running: 1, load: 0.5, load_avg_1m: 1.2, started_at: "2026-01-05T10:00:00.000Z", last_heartbeat: "2026-01-05T10:03:12.250Z", heartbeat_age_s: 0.4}], count: 1, slots: 2, running: 1, live_within_s: 10, store: postgresql}
        '503': {$ref: '#/components/responses/Unavailable'}
  /metrics:
    get:
      operationId: metrics
      summary: Prometheus text exposition.
      security: []  # no write token; the read token when the server has one (401)
      description: |
        ra_http_requests_total{method,route,status}, ra_http_request_duration_seconds{method,route}
        (histogram), ra_jobs{kind,state}, ra_job_queue_depth, ra_jobs_running_local,
        ra_jobs_finished_total{kind,state}, ra_job_duration_seconds_sum/_count{kind},
        ra_sim_steps_total, ra_up, ra_build_info.
      responses:
        '401': {$ref: '#/components/responses/ReadUnauthorized'}
        '403': {$ref: '#/components/responses/HostForbidden'}
        '200':
          description: Metrics.
          content:
            text/plain:
              schema: {type: string}
              example: "ra_job_queue_depth 0\n"
  /v1/validate:
    post:
      operationId: validate
      summary: Compile and audit a spec without storing it (CI lint).
      security: []  # no write token; the read token when the server has one (401)
      requestBody:
        required: true
        content:
          application/json:
            schema:
              type: object
              required: [source]
              properties:
                source: {type: string}
                params: {type: object, additionalProperties: {type: number}}
                env: {type: object, description: Sets the audit's state box.}
            example: {source: "off_track ? -1 : 1"}
          text/plain:
            schema: {type: string, description: "The spec itself (curl --data-binary @spec.rwd -H 'Content-Type: text/plain')."}
      responses:
        '401': {$ref: '#/components/responses/ReadUnauthorized'}
        '403': {$ref: '#/components/responses/HostForbidden'}
        '200':
          description: The spec compiles; its parameters, variables and static audit.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/ValidateResult'}
              example:
                ok: true
                overrides: {}
                params: []
                variables: [off_track]
                nodes: 5
                instructions: 1
                audit:
                  range: [-1.0, 1.0]
                  in_lane: [1.0, 1.0]
                  off_track: [-1.0, -1.0]
                  depends_on: [off_track]
                  in_lane_depends_on: []
                  warnings:
                    - {code: constant-in-lane, message: "the in-lane reward is constant (1): a sparse signal that only tells staying from leaving", line: 1, col: 1}
        '400': {$ref: '#/components/responses/BadRequest'}
        '413': {$ref: '#/components/responses/TooLarge'}
        '422': {$ref: '#/components/responses/Invalid'}
  /v1/compare:
    post:
      operationId: compareRewards
      summary: Compare rewards without search (synchronous, capped; docs/analysis.md).
      description: >-
        Equivalence certificates for every pair (equivalent with the reason, not_equivalent
        with a replayed counterexample, or unknown), the equivalence classes with their
        canonical keys, the DARD/STARC distance matrix with bootstrap intervals and each
        reward's Kendall tau on the trajectory bank. Runs in the request (about a CPU-second
        at the caps of GET /v1/limits "compare"); one at a time, 503 compare_busy otherwise.
      security: []  # public: no token needed (it stores nothing)
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/CompareRequest'}
            example: {rewards: [{name: r4, source: "off_track ? 0 : 1"}, {name: r5, source: "off_track ? -1 : 1"}], tracks: 3, transitions: 2000}
      responses:
        '200':
          description: The comparison.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/CompareResult'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '404': {$ref: '#/components/responses/NotFound'}
        '413': {$ref: '#/components/responses/TooLarge'}
        '422': {$ref: '#/components/responses/Invalid'}
        '503': {$ref: '#/components/responses/Unavailable'}
  /v1/rewards:
    post:
      operationId: createReward
      summary: Validate, audit and store a spec.
      security: [{bearer: []}]
      parameters:
        - {name: name, in: query, description: "The name, when the body is text/plain.", schema: {type: string}}
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/RewardInput'}
            example: {name: r5, source: "off_track ? -1 : 1"}
          text/plain:
            schema: {type: string, description: "The spec itself; the name comes from ?name=."}
      responses:
        '201':
          description: Stored (Location names it).
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Reward'}
              example:
                id: rwd_5a1c0e4b9d2f3a71
                name: r5
                source: "off_track ? -1 : 1"
                params: {}
                created_at: "2026-12-12T10:59:44.070Z"
                spec: {params: [], variables: [off_track], nodes: 5, instructions: 1, audit: {range: [-1.0, 1.0], in_lane: [1.0, 1.0], off_track: [-1.0, -1.0], depends_on: [off_track], in_lane_depends_on: [], warnings: []}}
                links: {self: /v1/rewards/rwd_5a1c0e4b9d2f3a71}
        '200':
          description: The same name and source were already stored; the existing record.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Reward'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '409': {$ref: '#/components/responses/Conflict'}
        '413': {$ref: '#/components/responses/TooLarge'}
        '422': {$ref: '#/components/responses/Invalid'}
    get:
      operationId: listRewards
      summary: Stored specs, oldest first.
      security: []  # no write token; the read token when the server has one (401)
      parameters:
        - {$ref: '#/components/parameters/Limit'}
        - {$ref: '#/components/parameters/PageToken'}
      responses:
        '401': {$ref: '#/components/responses/ReadUnauthorized'}
        '403': {$ref: '#/components/responses/HostForbidden'}
        '200':
          description: A page.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/RewardList'}
              example: {rewards: [], next_page_token: null}
        '400': {$ref: '#/components/responses/BadRequest'}
  /v1/rewards/{id}:
    parameters:
      - {$ref: '#/components/parameters/Id'}
    get:
      operationId: getReward
      summary: One stored spec.
      security: []  # no write token; the read token when the server has one (401)
      responses:
        '401': {$ref: '#/components/responses/ReadUnauthorized'}
        '403': {$ref: '#/components/responses/HostForbidden'}
        '200':
          description: The spec.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Reward'}
        '404': {$ref: '#/components/responses/NotFound'}
    delete:
      operationId: deleteReward
      summary: Delete a spec (409 while a queued or running job uses it).
      security: [{bearer: []}]
      responses:
        '200':
          description: Deleted.
          content:
            application/json:
              schema:
                type: object
                required: [id, deleted]
                properties:
                  id: {type: string}
                  deleted: {type: boolean}
              example: {id: rwd_5a1c0e4b9d2f3a71, deleted: true}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '404': {$ref: '#/components/responses/NotFound'}
        '409': {$ref: '#/components/responses/Conflict'}
  /v1/jobs:
    post:
      operationId: submitJob
      summary: Queue a rank, train, mpc, tune or gate job.
      security: [{bearer: []}]
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/JobRequest'}
            example: {kind: rank, rewards: [rwd_5a1c0e4b9d2f3a71, {name: keep, source: "1 - abs(d)"}], tracks: {seed: 0, count: 5}, mcts: {iterations: 20}, env: {max_steps: 200}, ladder: {axis: speed, levels: [10, 30, 50]}}
      responses:
        '202':
          description: Queued (Location names it).
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Job'}
              example: {id: job_53647c0b6d99e52c, kind: rank, state: queued, progress: 0, eta_s: null, created_at: "2026-12-12T11:30:43.431Z", started_at: null, finished_at: null, attempts: 0, cancel_requested: false, pinned: false, config: {kind: rank}, result: null, error: null, links: {self: /v1/jobs/job_53647c0b6d99e52c}}
        '200':
          description: An identical succeeded job (`cached` is true).
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Job'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '409': {$ref: '#/components/responses/Conflict'}
        '413': {$ref: '#/components/responses/TooLarge'}
        '422': {$ref: '#/components/responses/Invalid'}
        '429': {$ref: '#/components/responses/QueueFull'}
        '503': {$ref: '#/components/responses/Unavailable'}
    get:
      operationId: listJobs
      summary: Jobs, newest first.
      security: []  # no write token; the read token when the server has one (401)
      parameters:
        - {name: state, in: query, schema: {type: string, enum: [queued, running, succeeded, failed, cancelled]}}
        - {name: kind, in: query, schema: {type: string}}
        - {$ref: '#/components/parameters/Limit'}
        - {$ref: '#/components/parameters/PageToken'}
      responses:
        '401': {$ref: '#/components/responses/ReadUnauthorized'}
        '403': {$ref: '#/components/responses/HostForbidden'}
        '200':
          description: A page (jobs without config and result).
          content:
            application/json:
              schema: {$ref: '#/components/schemas/JobList'}
              example: {jobs: [{id: job_53647c0b6d99e52c, kind: rank, state: running, progress: 0.4, eta_s: 3.2, created_at: "2026-12-12T11:30:43.431Z", started_at: "2026-12-12T11:30:43.437Z", finished_at: null, attempts: 1, cancel_requested: false, pinned: false, links: {self: /v1/jobs/job_53647c0b6d99e52c}}], next_page_token: null}
        '400': {$ref: '#/components/responses/BadRequest'}
  /v1/jobs/{id}:
    parameters:
      - {$ref: '#/components/parameters/Id'}
    get:
      operationId: getJob
      summary: A job; `?wait=SECONDS` (≤ 60) long-polls until it ends or the time passes.
      security: []  # no write token; the read token when the server has one (401)
      parameters:
        - {name: wait, in: query, schema: {type: integer, minimum: 0, maximum: 60}}
      responses:
        '401': {$ref: '#/components/responses/ReadUnauthorized'}
        '403': {$ref: '#/components/responses/HostForbidden'}
        '200':
          description: The job.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Job'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '404': {$ref: '#/components/responses/NotFound'}
    delete:
      operationId: deleteJob
      summary: "Delete a finished job with its artifacts (its model among them), tasks and webhook deliveries; 409 while it is queued or running (cancel it first), pinned, or a later job's from_job names it."
      security: [{bearer: []}]
      responses:
        '200':
          description: Deleted. Its space is free for new rows at once; a SQLite file shrinks at the next GC pass (incremental vacuum).
          content:
            application/json:
              schema:
                type: object
                required: [id, deleted]
                properties:
                  id: {type: string}
                  deleted: {type: boolean}
              example: {id: job_53647c0b6d99e52c, deleted: true}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '404': {$ref: '#/components/responses/NotFound'}
        '409': {$ref: '#/components/responses/Conflict'}
  /v1/jobs/{id}/pin:
    parameters:
      - {$ref: '#/components/parameters/Id'}
    post:
      operationId: pinJob
      summary: Pin a job (any state) so neither GC nor DELETE removes it.
      security: [{bearer: []}]
      responses:
        '200':
          description: The job, pinned (without config and result, as in listings).
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Job'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '404': {$ref: '#/components/responses/NotFound'}
    delete:
      operationId: unpinJob
      summary: Unpin a job; retention may delete it again.
      security: [{bearer: []}]
      responses:
        '200':
          description: The job, unpinned (without config and result, as in listings).
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Job'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '404': {$ref: '#/components/responses/NotFound'}
  /v1/jobs/{id}/verdict:
    parameters:
      - {$ref: '#/components/parameters/Id'}
    get:
      operationId: getVerdict
      summary: "A gate job's verdict: 200 once it succeeded, 202 while queued or running; `?wait=SECONDS` (≤ 60) long-polls."
      security: []  # no write token; the read token when the server has one (401)
      parameters:
        - {name: wait, in: query, schema: {type: integer, minimum: 0, maximum: 60}}
      responses:
        '401': {$ref: '#/components/responses/ReadUnauthorized'}
        '403': {$ref: '#/components/responses/HostForbidden'}
        '200':
          description: The verdict, with one outcome per rule and one reason per failed rule.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Verdict'}
              example:
                job_id: job_53647c0b6d99e52c
                state: succeeded
                verdict: fail
                reasons: ["not_worse: mean steps difference (candidate - baseline), paired over seeds -41.20 steps, 95 % CI [-60.31, -22.09]; candidate worse (interval below 0)"]
                rules:
                  - {rule: not_worse, passed: false, figure: "mean steps difference (candidate - baseline), paired over seeds", value: -41.2, ci: [-60.31, -22.09], ci_level: 0.95, threshold: "worse only when the 95 % paired interval is entirely on the worse side of 0", message: "not_worse: mean steps difference (candidate - baseline), paired over seeds -41.20 steps, 95 % CI [-60.31, -22.09]; candidate worse (interval below 0)"}
                candidate: survival
                baseline: centering
                links: {job: /v1/jobs/job_53647c0b6d99e52c, junit: /v1/jobs/job_53647c0b6d99e52c/artifacts/junit.xml}
        '202':
          description: Not finished yet (no verdict).
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Verdict'}
              example: {job_id: job_53647c0b6d99e52c, state: running, verdict: null, progress: 0.4, links: {job: /v1/jobs/job_53647c0b6d99e52c}}
        '400': {$ref: '#/components/responses/BadRequest'}
        '404': {$ref: '#/components/responses/NotFound'}
        '409': {$ref: '#/components/responses/Conflict'}
  /v1/jobs/{id}/webhooks:
    parameters:
      - {$ref: '#/components/parameters/Id'}
    get:
      operationId: listJobWebhooks
      summary: "The job's webhook deliveries: state, attempts and the last answer."
      security: []  # no write token; the read token when the server has one (401)
      responses:
        '401': {$ref: '#/components/responses/ReadUnauthorized'}
        '403': {$ref: '#/components/responses/HostForbidden'}
        '200':
          description: The deliveries, oldest first.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/WebhookList'}
              example: {job_id: job_53647c0b6d99e52c, webhooks: [{id: whk_0c9e1d2f3a4b5c6d, url: "http://127.0.0.1:9000/hook", state: delivered, attempts: 2, last_status: 200, last_error: null, created_at: "2026-12-12T11:30:43.431Z", updated_at: "2026-12-12T11:30:45.102Z", delivered_at: "2026-12-12T11:30:45.102Z"}]}
        '404': {$ref: '#/components/responses/NotFound'}
  /v1/jobs/{id}/cancel:
    parameters:
      - {$ref: '#/components/parameters/Id'}
    post:
      operationId: cancelJob
      summary: Cancel a queued or running job (a running one stops within a second).
      security: [{bearer: []}]
      responses:
        '200':
          description: The job, normally in state cancelled.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Job'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '404': {$ref: '#/components/responses/NotFound'}
        '409': {$ref: '#/components/responses/Conflict'}
  /v1/jobs/{id}/artifacts:
    parameters:
      - {$ref: '#/components/parameters/Id'}
    get:
      operationId: listArtifacts
      summary: "A job's artifacts: networks, trajectories (CSV/JSON), search trees, reports."
      security: []  # no write token; the read token when the server has one (401)
      responses:
        '401': {$ref: '#/components/responses/ReadUnauthorized'}
        '403': {$ref: '#/components/responses/HostForbidden'}
        '200':
          description: The list.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/ArtifactList'}
              example: {job_id: job_c7fb73e055d657ba, artifacts: [{id: art_85a9d4d6bd4705ac, name: ranking.csv, kind: report, content_type: text/csv, size: 320, created_at: "2026-12-12T11:48:21.437Z", href: /v1/artifacts/art_85a9d4d6bd4705ac}]}
        '404': {$ref: '#/components/responses/NotFound'}
  /v1/jobs/{id}/artifacts/{name}:
    parameters:
      - {$ref: '#/components/parameters/Id'}
      - {name: name, in: path, required: true, description: "The artifact's file name (ranking.csv, model.radqn, …).", schema: {type: string}}
    get:
      operationId: getJobArtifact
      parameters:
        - {name: Range, in: header, required: false, description: "One byte range (`bytes=START-END`, `bytes=START-`, `bytes=-SUFFIX`) to resume a download; answered with 206 and Content-Range, 416 when it starts at or past the end. Several ranges, another unit or an invalid set are ignored (200, the whole artifact); docs/service.md rows RG-1..RG-16.", schema: {type: string}}
        - {name: If-Range, in: header, required: false, description: "The artifact's ETag: the range applies only when it matches (otherwise 200, the whole artifact).", schema: {type: string}}
      summary: A job's artifact by file name, with its content type.
      security: []  # no write token; the read token when the server has one (401)
      responses:
        '401': {$ref: '#/components/responses/ReadUnauthorized'}
        '403': {$ref: '#/components/responses/HostForbidden'}
        '200':
          description: "The contents, with the artifact's own content type: text/csv (ranking.csv, trajectories.csv, curve.csv), application/json (report.json, …), application/xml (junit.xml), application/octet-stream (model.radqn)."
          content:
            text/csv:
              schema: {type: string}
            application/json:
              schema: {}
            application/xml:
              schema: {type: string}
            text/plain:
              schema: {type: string}
            application/octet-stream:
              schema: {type: string, format: binary}
        '206':
          description: "The requested byte range of the contents (Content-Range says which), with the artifact's own content type."
          content:
            application/octet-stream:
              schema: {type: string, format: binary}
        '404': {$ref: '#/components/responses/NotFound'}
  /v1/artifacts/{id}:
    parameters:
      - {$ref: '#/components/parameters/Id'}
    get:
      operationId: getArtifact
      parameters:
        - {name: Range, in: header, required: false, description: "One byte range (`bytes=START-END`, `bytes=START-`, `bytes=-SUFFIX`) to resume a download; answered with 206 and Content-Range, 416 when it starts at or past the end. Several ranges, another unit or an invalid set are ignored (200, the whole artifact); docs/service.md rows RG-1..RG-16.", schema: {type: string}}
        - {name: If-Range, in: header, required: false, description: "The artifact's ETag: the range applies only when it matches (otherwise 200, the whole artifact).", schema: {type: string}}
      summary: An artifact's bytes with its content type.
      security: []  # no write token; the read token when the server has one (401)
      responses:
        '401': {$ref: '#/components/responses/ReadUnauthorized'}
        '403': {$ref: '#/components/responses/HostForbidden'}
        '200':
          description: "The contents, with the artifact's own content type (as for /v1/jobs/{id}/artifacts/{name})."
          content:
            text/csv:
              schema: {type: string}
            application/json:
              schema: {}
            application/xml:
              schema: {type: string}
            text/plain:
              schema: {type: string}
            application/octet-stream:
              schema: {type: string, format: binary}
        '206':
          description: "The requested byte range of the contents (Content-Range says which), with the artifact's own content type."
          content:
            application/octet-stream:
              schema: {type: string, format: binary}
        '404': {$ref: '#/components/responses/NotFound'}
        '416':
          description: "The range starts at or past the end (or is a zero suffix, `bytes=-0`); Content-Range is `bytes */LEN`."
          headers:
            Content-Range:
              schema: {type: string}
              description: "bytes */LEN"
          content:
            application/json:
              schema: {$ref: '#/components/schemas/ErrorBody'}
              example: {error: {code: range_not_satisfiable, message: "the range starts at or past the end of the artifact (or asks for zero bytes); Content-Range gives its length", request_id: 5e7d2d5d-12}}
  /v1/models/{id}/act:
    parameters:
      - name: id
        in: path
        required: true
        description: A model artifact id or the id of the train job that produced it.
        schema: {type: string}
    post:
      operationId: act
      summary: Q-values and greedy action of a trained network for one observation.
      security: []  # no write token; the read token when the server has one (401)
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/ActRequest'}
            example: {obs: [0.1, 0.02, 0, 0, 0, 0, 0, 0, 0, 0]}
      responses:
        '401': {$ref: '#/components/responses/ReadUnauthorized'}
        '403': {$ref: '#/components/responses/HostForbidden'}
        '200':
          description: The network's answer.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/ActResult'}
              example: {q: [2.846, 2.904, 2.822], action: 1, model_id: art_c5b53d53421ba3d0}
        '400': {$ref: '#/components/responses/BadRequest'}
        '404': {$ref: '#/components/responses/NotFound'}
        '422': {$ref: '#/components/responses/Invalid'}
        '503': {$ref: '#/components/responses/Unavailable'}
