# The embedded grounder's domain lexicon, revision 2 (frame-lexicon/1).
#
# Revision 2 is revision 1 with more shop-floor discourse and symptom words, and turns on the
# reading rules listed under `rules` (revision 1 turns on none, and still reads as it did).
#
# Words and phrases as metrology, GD&T and shop-floor usage have them, written from that usage,
# not from any specification's aliases. Phrases are matched on lemmas (lemminflect), so give
# one form of each word; multi-word phrases match as a run of words. A revision is never edited
# once shipped: a ledger's InstructionGrounded events pin the revision and its content hash,
# and `frame replay` re-grounds with that revision. Change the lexicon by adding r3.yaml.
schema: frame-lexicon/1
revision: 2

# reading rules (app.domain.grounding.embedded): landmarks - "the end with the drain hole":
# words S's face descriptions use for a feature it does not inspect find the face that carries
# it; sentences - a word waiting for the feature
# or face it says something of ("bolt onto ...") waits no further than its sentence's end;
# coordination - characteristics after "and" that follow a request's own characteristics
# ("the holes for size and position") are of that request's features; anaphora - "the same
# face", "that same hole" is the face or feature named last, "the first one" the first of the
# features named last, and an ordinal that numbers no feature ("tell me first") is neutral;
# datums - S's datum ids are a datum reference frame ("to A-P|A-B"), or after a face word the
# face ("datum face A-P"), a feature id range ("H1 thru H4") and "#1" opening an instruction
# are features, a letter before '=' or a number is a coordinate ("u=32"), and the
# part's own designation ("L2A") is the part; concept-roles - words saying what features are
# for ("all four", "mounting") before S's name for them say which of them; geometry - "the hole
# opposite H3", "next to H1", "in line with hole 2" narrow by S's basic locations; apposition -
# references alone after a request, on faces it already names ("..., the inner face with the
# counterbores on it"), say again which face is meant, and narrow the request to it; counts -
# "the side with one groove" is the face carrying that many, and a count larger than the
# features a reference can mean ("the four screw seats" where S inspects two) abstains;
# symbols - the GD&T symbols are read (flatness, runout) or refused (the others), never
# dropped; relations - "the inner face with the two counterbores": place and relation both
# say which face
rules: [landmarks, sentences, coordination, anaphora, datums, concept-roles,
        geometry, apposition, counts, symbols, relations]

# characteristic senses: a phrase selects requirements of any of the characteristics listed
characteristics:
  flatness:
    selects: [flatness]
    phrases: [flat, flatness, flatly, warp, warpage, warping, bow, bowed, bowing, planar,
              planarity, plane, twist, twisted, dish, dished, cupped, wavy, waviness,
              level, true, trueness, bent, bend, distortion, distorted, "form", out of flat,
              rock, rocks, rocking, potato chip, potato chipped, potato chipping, saddle,
              saddled, crowned, crown, hogged, out of true, "⏥"]
  position:
    selects: [true_position]
    phrases: [position, positional, true position, tp, where, located, location, locate,
              placement, offset, off centre, off center, misplaced, drift, pos, positioned,
              "⌖", in the right place, in the right spot, in place, where it should be,
              where they should be, line up, lines up, lined up, hole pattern]
  size:
    selects: [diameter, outer_diameter, inner_diameter, depth, seat_depth, inner_depth,
              groove_length, groove_width, groove_depth, step_height]
    phrases: [size, sized, sizing, how big, big enough, small enough, oversize, undersize, measure up, how large, how small, to size, on size,
              in size, sloppy, loose, too loose, too tight, oversized, undersized]
  diameter:
    selects: [diameter, outer_diameter, inner_diameter]
    phrases: [diameter, dia, diam, "⌀", "ø", bore size, hole size, bore diameter, dias,
              diameters, across flats]
  outer_diameter:
    selects: [outer_diameter]
    phrases: [outer diameter, outside diameter, od, seat diameter,
              head diameter, big diameter, large diameter, outer dia, outside dia, big dia,
              large dia]
  inner_diameter:
    selects: [inner_diameter]
    phrases: [inner diameter, inside diameter, through diameter, small diameter, id,
              inner dia, inside dia, small dia, pilot diameter, through hole diameter]
  both_diameters:
    selects: [outer_diameter, inner_diameter]
    phrases: [outer and inner, inner and outer, outside and inside, inside and outside,
              od and id, id and od]
  width:
    selects: [groove_width, diameter, outer_diameter, inner_diameter]
    phrases: [width, wide, breadth, narrow, wide enough, how wide]
  length:
    selects: [groove_length]
    phrases: [length, lengthwise, how long, long enough, too long, too short]
  depth:
    selects: [depth, seat_depth, inner_depth, groove_depth, step_height]
    phrases: [depth, deep, how deep, deepness, shallow, sink, sunk, deep enough]
  seat_depth:
    selects: [seat_depth]
    phrases: [seat depth, spotface depth, shoulder depth, seat height]
  height:
    selects: [step_height]
    phrases: [height, how high, how tall, rise, step height, step down, step up]
  coaxiality:
    selects: [coaxiality]
    phrases: [coaxial, coaxiality, co axial, concentric, concentricity, runout, run out,
              centred, centered, centring, centering, aligned, alignment, run true, runs true,
              running true, same axis, on axis, axis, "◎", eccentric, eccentricity,
              wobble, "↗", "⌰"]
  parallelism:
    selects: [parallelism]
    phrases: [parallel, parallelism, "∥", skew, skewed, askew, run parallel]
  defect:
    selects: [defect_depth]
    phrases: [dent, dented, ding, dinged, nick, nicked, scratch, scratched, gouge, damage,
              damaged, defect, defective, blemish, bump, chip, chipped, crater, pit, pitted,
              pitting, scuff, scuffed, impact, dimple, divot, flaw, handling damage, bang,
              banged, knock, knocked, knocks, bash, bashed, dinged up, undamaged, damage free,
              unmarked, unblemished, marred, marks, marked up]
  spacing:
    selects: [spacing]
    phrases: [spacing, space, spaced, distance, apart, pitch, centre to centre,
              center to center, centre distance, center distance, c c, between,
              separation, gap, how far apart, span]
  pitch_circle:
    # the diameter of the circle through the hole centres: where the holes are, and how far
    # apart, not how big any one of them is
    selects: [spacing, true_position]
    phrases: [bolt circle diameter, pitch circle diameter, pcd, bcd, pitch diameter,
              hole circle diameter, bolt circle size, pitch circle size, bolt pcd]
  consistency:
    selects: [consistency]
    phrases: [consistent, consistency, same, uniform, uniformity, equal, match, matching,
              identical, alike, vary, variation, difference, differ, equally, evenly,
              each other, one another]
  any:
    selects: [diameter, depth, true_position, flatness, outer_diameter, inner_diameter,
              seat_depth, inner_depth, coaxiality, groove_length, groove_width, groove_depth,
              parallelism, step_height, defect_depth, consistency, spacing]
    phrases: [geometry, geometric, tolerance, toleranced, tolerances, spec, specs,
              specification, in spec, out of spec, to print, to drawing, to spec, gd t, gdt,
              measurement, measurements, dimension, dimensions, dimensional, dimensionally, accuracy, accurate, acceptable,
              conform, conformance, conforming, within tolerance, in tolerance, callout,
              callouts, call out, characteristic, characteristics, check there is,
              every check, all checks, ok to drawing]

# feature words: the feature types a word can name
features:
  hole:
    types: [hole, counterbore]
    phrases: [hole, bore, drilled hole, opening, port, thru hole, through hole,
              blind hole, orifice, passage, bore hole, through bore,
              clearance hole, clearance bore, clearance holes]
  plain_hole:
    # a hole that is only a hole: not a counterbore
    types: [hole]
    phrases: [plain hole, plain bore, simple hole, plain drilled hole, plain through hole,
              non counterbored hole, uncounterbored hole]
  counterbore:
    types: [counterbore]
    phrases: [counterbore, counterbored, counter bore, c bore, cbore, spot face, spotface,
              seat, screw seat, screw pocket, pocket, socket, head pocket, recess, cup,
              counter sink, countersink, cb, cbs, cb s, c b, counterbor]
  groove:
    types: [groove]
    phrases: [groove, slot, channel, keyway, key way, gland, track, guide, guideway, relief,
              recess, trench, o ring groove, oring groove, o ring channel, seal groove]
  step:
    types: [step, ]
    phrases: [step, shoulder, ledge, tread, riser, stepped, terrace, rebate, rabbet]

# what a feature is for: words that narrow a feature mention to the features of concepts
# whose names carry a word of the same role
roles:
  fastening: [bolt, mount, mounting, fixing, fasten, fastening, screw, clamp, clamping,
              attachment, attach, fixture, cap screw, fixing]
  locating: [locate, locating, location, pin, dowel, datum, reference, pilot, register,
             registration, alignment, guide]
  sealing: [seal, sealing, o ring, oring, gasket, leak, pressure, fluid, port]
  pattern: [pattern, circle, pcd, bolt circle, pitch circle, array, set, group, row, pair]

# region words: a face, and how people point at one
regions:
  words: [face, surface, side, end, plane, flank, wall, land]
  # words that name a part of the workpiece; matched against region ids and descriptions
  places: [top, bottom, underside, under side, back, front, base, upright, leg, mantle,
           foot, flange, rear, inner, outer, long, short, large, small, big,
           main, gasket, mounting, locating, sealing, seal, datum, reference, end, side]

# function senses: what an instruction asks the part to do
functions:
  assembly:
    phrases: [assemble, assembly, assembled, mount, install, installation, fit, fitting,
              fit up, bolt on, bolt onto, bolt up, bolt down, bolt together, attach,
              go together, mate, mating, put together, ready for assembly, interface,
              fitter, build, line side, hand over, bolt it, bolt them, put it together,
              put them together, put this together, fit together, screw down, screw it down,
              screw on, screw together, bolt to]
  sealing:
    phrases: [seal, sealing, leak, leaky, leakage, leak tight, tight, tightness, watertight,
              airtight, pressure tight, hold pressure, gasket, weep, drip, leaker, leakproof,
              leak proof, leak free, seal properly]
  whole:
    phrases: [everything, entire, entirely, complete, completely, whole, full, fully, all,
              every, drawing, print, all over, first article, fai, 100 percent, top to bottom,
              each and every, anything, release, ship, shipping, shipment,
              dispatch, deliver, delivery, sign "off", pass, accept, acceptance,
              good to go, ready, buy "off", ppap, final inspection, everything else,
              the rest, full inspection, full layout, layout]
# whole-part words that, beside any other target, only quantify it ("everything on face A",
# "all four holes", "the groove, checked against the drawing"): never widen to the whole part
quantifiers: [all, every, each, full, fully, complete, completely, entire, entirely, whole,
              anything, everything, drawing, print, ready]

# exclusions: "everything except the flatness of face B". A scope is never narrowed by an
# exclusion (the excluded requirements are inspected as well, which costs time, never a miss),
# and what follows one does not make "everything" a quantifier
exclusions: [except, excluding, exclude, apart from, other than, but not, not including,
             leave out, leaving out, ignore, ignoring, skip, skipping, minus, bar]

# words that, after a face and its features, say the features exit there ("the face where the
# holes come out"): the face is not where they were drilled from, so every face is read
exits: [come out, comes out, coming out, exit, exits, break out, breaks out, emerge, emerges,
        go through, goes through, break through]

# modifiers: words that say which feature or face is meant without naming a characteristic
# ("the big bore", "the hole opposite hole 1", "the upper groove"); a reference they modify
# is read without them, so the scope may be wider than meant, never narrower
modifiers: [big, bigger, biggest, small, smaller, smallest, large, larger, largest, little,
            long, longer, short, shorter, high, higher, low, lower, upper, inner, outer, inside,
            outside, centre, center, central, middle, dead, main, plain, single, opposite,
            diagonal, diagonally, across, next, adjacent, neighbouring, neighboring, nearest,
            nearer, closest, furthest, farthest, far, near, under, below, beneath, underneath,
            above, along, around, half, corner, edge, last, other, tiny, round, circular,
            straight, square, in line, in line with, inline, all four, all three, all two,
            both, radial, axial, circumferential, tall]

# what no specification of this system can inspect: a request for one of them is refused,
# naming it, whatever else the sentence says
outside: [roughness, surface roughness, finish, surface finish, ra, rz, texture, polish,
          paint, painted, painting, colour, color, coating, coated, plating, plated, anodise,
          anodize, anodised, anodized, weight, weigh, mass, hardness, thread,
          threaded, threads, tap, tapped, tapping, burr, burrs, deburr, deburring, deburred,
          sharp edge, count, how many, number of, quantity, temperature, label, labelled,
          marking, engraving, engraved, serial, serial number, part number, clean,
          cleanliness, dirty, contamination, corrosion, rust, rusty, crack, cracked, porosity,
          torque, material, alloy, chamfer, chamfered, fillet, radius, radii, perpendicular,
          perpendicularity, squareness, angle, angularity, cylindricity, roundness,
          straightness, volume, density, magnetic, weld, welded, "⏤", "○", "⌭", "⌒", "⌓",
          "∠", "⟂", "⌯", circularity, symmetry]

# words that relate a region to features it carries ("the face with the bolt holes")
relations: [with, carry, carries, carrying, have, has, having, hold, holding, contain, containing,
            bear, bearing, that, which, where, host, hosting, featuring, got]

# references by number
ordinals: {first: 1, second: 2, third: 3, fourth: 4, fifth: 5, sixth: 6, seventh: 7,
           eighth: 8, ninth: 9, tenth: 10, 1st: 1, 2nd: 2, 3rd: 3, 4th: 4, 5th: 5, 6th: 6}
numbers: {one: 1, two: 2, three: 3, four: 4, five: 5, six: 6, seven: 7, eight: 8, nine: 9,
          ten: 10}
number_words: [number, "no", nr, num, "#"]

# words that carry no requirement: requests, politeness, articles, the part itself
neutral: [a, an, the, this, that, these, those, it, its, it s, is, are, was, were, be, been,
          being, am, do, does, did, done, doing, to, of, "on", in, at, for, from, by, about,
          and, or, also, plus, as, well, too, then, than, so, if, whether, any, some, both,
          either, each, its, our, their, your, my, me, we, us, you, they, them, i, he, she,
          his, her, there, here, now, just, only, please, pls, plz, kindly, thank, thanks,
          thx, cheers, could, can, would, will, shall, should, must, may, might, need, needs,
          want, wants, like, let, lets, let s, make, sure, confirm, check, checking, checked,
          verify, verifying, verification, inspect, inspecting, inspection, examine, measure,
          measuring, measured, test, testing, tested, look, looking, see, tell, report,
          find, find out, determine, evaluate, assess, review, gauge, qualify, validate,
          control, scan, probe, get, give, take, run, do a, perform, carry out, go over,
          go, over, into, onto, up, down, out, "off", one, ones, part, piece, workpiece, work
          piece, component, item, unit, sample, job, article, thing, stuff, cube, block,
          bracket, cylinder, manifold, hub, housing, body, what, which, how, why, when,
          who, whose, not, "no", "yes", is it, all, again, before, after, still, yet, already,
          very, really, quite, enough, within, per, according, against, vs, versus, via,
          with, without, ok, okay, hi, hello, hey, team, guy, folk, question, quick, quickly,
          asap, urgent, today, shift, operator, qa, qc, quality, engineer, engineering,
          requirement, requirements, feature, features, characteristic, value, values,
          result, results, number, reading, readings, data, status, state, actual, actually,
          properly, correctly, right, ok, fine, within, limit, limits, tolerance, note, per,
          called, out, call, callout, callouts, listed, shown, specified, given, stated,
          required, spec d, drawing s, print s, customer s, e g, i e, etc, whatever,
          something, anything else, bit, lot, lots, much, many, more, most, less, least,
          other, another, same, own, such, way, kind, sort, type, case, time, place, point,
          area, region, zone, spot, worried, worry, concern, concerned, complain, complaint,
          complained, suspect, suspicious, think, thought, believe, know, seem, seems, looks,
          appear, appears, possible, possibly, maybe, perhaps, might, probably, sure,
          happen, happened, came, come, coming, back, incoming, goods, received, receiving,
          supplier, vendor, lot, batch, order, work order, wo, instruction, task, request,
          ask, asked, asking, help, want to know, wonder, wondering, curious, whether or not,
          mm, millimetre, millimeter, micron, um, thou, inch, '"', nothing, else, cut, put,
          says, say, said, morning, tomorrow, tonight, night, yesterday, week, advance,
          moment, mind, appreciate, appreciated, allow, allowed, include, included, itself,
          themselves, mean, means, stop, fail, failed, qe, ref, wrt, relative, except, once,
          bother, matter, affect, book, booked, audit, during, scrap, keep,
          keeps, max, maximum, min, minimum, thru, through, isn't, don't, doesn't, won't,
          can't, aren't, didn't, wasn't, shouldn't, couldn't, wouldn't, haven't, hasn't,
          we're, they're, you're, we'd, i'd, i'm, we'll, i'll, you'll, we've, i've, ok'd,
          plus, first thing, last time, next time, come, comes, came out, go in,
          drop, drops, sit, sits, sitting, seat in, lie, lies, stay, hold, end up, ended up,
          looks like, seems like, anyone, someone, everyone, nobody, thing, things, sure thing,
          nominal, actual, reading, value, per print, as drawn, drawn, drawing says,
          specified, customer, customers, supplier, assembly line, line, station, cell, robot,
          machine, machined, machining, made, make, go back, send back, sent back, return, returned, produced, built, drill, drilled, milled,
          turned, new, old, first off, last off, production, prototype,
          # general request and shop-floor discourse (written from usage, not from any corpus)
          try, start, finish, send, sent, use, used, using, show, write, record, log, flag,
          fix, rework, repair, replace, change, adjust, reject, rejected, quarantine, approve,
          approved, hold on, afternoon, evening, soon, later, always, never, sometimes, often,
          usually, pretty, rather, regards, best, boss, mate, sir, great, nice, cool, yes,
          inspector, shop, floor, lathe, mill, cnc, program, programme, setup, set up, tool,
          tooling, gage, cmm, sheet, rev, revision, issue, issues, problem, problems, reason,
          because, since, due, so that, in order to, ensure, double check, recheck, re check,
          re measure, remeasure, verify that, look at, have a look, take a look, go ahead,
          proceed, continue, finally, first of all, also please, as well as, along with, together
          with, including, only the, just the, exactly, precisely, roughly, approximately,
          about, around the, hopefully, thank you, many thanks, ta, much appreciated, good day,
          dear, fyi, btw, note that, heads up, following, below listed, above mentioned,
          attached, per the, as per, according to, based on, in terms of, regarding, re,
          concerning, with respect to, in particular, particularly, especially, specifically,
          mainly, mostly, main thing, priority, important, critical, key, focus, focus on,
          pay attention, attention, careful, carefully, closely, thorough, thoroughly, quick
          look, quick check, spot check, sanity check, once over, last step, next step,
          before assembly, after machining, after cleaning, returned part, reworked part, good
          part, bad part, suspect part, this one, that one, these ones, those ones, each one,
          one of them, both of them, all of them, any of them, none, neither, nor,
          # what a part meets in use (the mating parts and their sides), not what is inspected
          cover, lid, cap, slide, carriage, mating part, counterpart, pump, gearbox, supply,
          screwed on, bolted on, fitted, installed, in service, disc, plate, ring,
          frame, fixture, rig, test rig, bench, jig, mating plate, cover plate, end cover,
          end cap, side cover, screw head,
          screw heads, cap screw, cap screws, head, heads, bolt head, bolt heads, key,
          # discourse and symptoms: what went wrong or who asks, not what is inspected
          while, meanwhile, while you re at it, while you're at it, together, correct,
          incorrect, correctly, free, free of, absolute, absolutely, proud, sit proud,
          sitting proud, sat proud, stand proud, standing proud, pinch, pinched, pinching,
          squeeze, squeezed, nip, nipped, touch, touched, leave, left, field, field return,
          op, operation, lead, shift lead, supervisor, foreman, overall, in total, total,
          first article, fai, go no go, go nogo, bottomed out, bottom out, bottoming,
          weeping, complaint, reported, report back, noticed, notice, saw, seen, found,
          spotted, looked, felt, feel, said so, last, lately, recently, usual,
          usually, normal, normally, trouble, troubles, wrong, bad, good, okay to]
