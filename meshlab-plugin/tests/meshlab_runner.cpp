// A headless front end for MeshLab 2022.02, which ships no meshlabserver: it
// loads MeshLab's plugins with libmeshlab-common's PluginManager, runs the
// filters of an .mlx script on a mesh and saves layers as PLY, the way
// meshlabserver (2020.09) and PyMeshLab do. Used by e2e_test.py; the same
// arguments as meshlabserver, so that the tests drive both alike:
//
//   meshlab_runner --plugins DIR -i IN -s SCRIPT.mlx
//                  [-o OUT [-l LAYER] [-m vc vq fc fq]]...
//   meshlab_runner --plugins DIR -d FILTERS.json
//
// - Each filter of the script is found by its name; its parameters start
//   from the filter's defaults (initParameterList) and the script's values
//   are set by name. A filter that fails (MeshLab 2022.02 throws
//   MLException) ends the run as in meshlabserver: "Problem with filter:
//   NAME" and the message, the log, exit status 255, nothing saved.
// - `-o OUT` saves the current layer, `-o OUT -l N` the N-th layer (0 the
//   first), binary PLY; `-m` adds vertex/face colour and quality.
// - The log (MeshLab's, which the filters write into) goes to stdout.
// - `-d` writes every filter with its parameters (name, type, default) and
//   what it declares it changes (postCondition) as JSON.
//
// SPDX-License-Identifier: MIT

#include <common/GLLogStream.h>
#include <common/globals.h>
#include <common/mlexception.h>
#include <common/plugins/interfaces/filter_plugin.h>
#include <common/plugins/plugin_manager.h>
#include <common/utilities/load_save.h>
#include <wrap/io_trimesh/export_ply.h>

#include <QApplication>
#include <QDir>
#include <QDomDocument>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>

#include <cstdio>
#include <exception>
#include <string>
#include <vector>

namespace {

struct Output
{
	QString path;
	int layer = -1; // -1: the current layer
	int mask = 0;
};

struct Args
{
	QString plugins, input, script, dump;
	std::vector<Output> outputs;
};

[[noreturn]] void usage(const char *why)
{
	std::fprintf(stderr,
	             "meshlab_runner: %s\n"
	             "usage: meshlab_runner --plugins DIR -i IN -s SCRIPT.mlx "
	             "[-o OUT [-l N] [-m vc vq fc fq]]...\n"
	             "       meshlab_runner --plugins DIR -d FILTERS.json\n",
	             why);
	std::exit(2);
}

Args parse(int argc, char **argv)
{
	Args a;
	for (int i = 1; i < argc; ++i) {
		const QString s = QString::fromLocal8Bit(argv[i]);
		auto next = [&]() -> QString {
			if (i + 1 >= argc)
				usage(qUtf8Printable(s + " needs a value"));
			return QString::fromLocal8Bit(argv[++i]);
		};
		if (s == "--plugins")
			a.plugins = next();
		else if (s == "-i")
			a.input = next();
		else if (s == "-s")
			a.script = next();
		else if (s == "-d")
			a.dump = next();
		else if (s == "-o")
			a.outputs.push_back(Output{next(), -1, 0});
		else if (s == "-l" && !a.outputs.empty())
			a.outputs.back().layer = next().toInt();
		else if (s == "-m" && !a.outputs.empty()) {
			while (i + 1 < argc && argv[i + 1][0] != '-') {
				const std::string m = argv[++i];
				using vcg::tri::io::Mask;
				if (m == "vc")
					a.outputs.back().mask |= Mask::IOM_VERTCOLOR;
				else if (m == "vq")
					a.outputs.back().mask |= Mask::IOM_VERTQUALITY;
				else if (m == "fc")
					a.outputs.back().mask |= Mask::IOM_FACECOLOR;
				else if (m == "fq")
					a.outputs.back().mask |= Mask::IOM_FACEQUALITY;
				else
					usage(("unknown -m attribute " + m).c_str());
			}
		} else
			usage(qUtf8Printable("unknown argument " + s));
	}
	if (a.plugins.isEmpty())
		usage("--plugins DIR is required");
	if (a.dump.isEmpty() && (a.input.isEmpty() || a.script.isEmpty()))
		usage("-i IN and -s SCRIPT.mlx (or -d FILE) are required");
	return a;
}

void printLog(const GLLogStream &log)
{
	for (const auto &entry : log.logStringList())
		std::printf("LOG: %d %s\n", entry.first, qUtf8Printable(entry.second));
	std::fflush(stdout);
}

bool progress(const int percent, const char *stage)
{
	(void) percent;
	(void) stage;
	return true;
}

struct Found
{
	FilterPlugin *plugin = nullptr;
	QAction *action = nullptr;
};

Found findFilter(PluginManager &pm, const QString &name)
{
	for (FilterPlugin *p : pm.filterPluginIterator())
		for (QAction *a : p->actions())
			if (p->filterName(a) == name)
				return Found{p, a};
	return Found{};
}

/// Sets the parameter `name` of `params` from a script's <Param>.
void setParameter(RichParameterList &params, const QDomElement &e, const QString &filter)
{
	const QString name = e.attribute("name"), type = e.attribute("type"),
	              value = e.attribute("value");
	if (params.findParameter(name) == params.end())
		throw MLException(QString("filter %1 has no parameter %2").arg(filter, name));
	bool ok = true;
	if (type == "RichInt" || type == "RichEnum")
		params.setValue(name, IntValue(value.toInt(&ok)));
	else if (type == "RichFloat" || type == "RichAbsPerc" || type == "RichDynamicFloat")
		params.setValue(name, FloatValue(value.toFloat(&ok)));
	else if (type == "RichBool") {
		ok = value == "true" || value == "false";
		params.setValue(name, BoolValue(value == "true"));
	} else
		throw MLException(QString("parameter %1 of %2: type %3 is not supported by this runner")
		                      .arg(name, filter, type));
	if (!ok)
		throw MLException(
			QString("parameter %1 of %2: cannot read %3 as %4").arg(name, filter, value, type));
}

int runScript(PluginManager &pm, const Args &a)
{
	MeshDocument md;
	for (FilterPlugin *p : pm.filterPluginIterator())
		p->setLog(&md.Log);

	QFile f(a.script);
	QDomDocument doc;
	if (!f.open(QIODevice::ReadOnly) || !doc.setContent(&f)) {
		std::fprintf(stderr, "meshlab_runner: cannot read the script %s\n", qUtf8Printable(a.script));
		return 2;
	}
	try {
		meshlab::loadMeshWithStandardParameters(a.input, md, &progress);
	} catch (const std::exception &e) {
		std::printf("Failed loading %s: %s\n", qUtf8Printable(a.input), e.what());
		return 255;
	}
	std::printf("Mesh %s loaded has %d vn %d fn\n", qUtf8Printable(a.input), md.mm()->cm.vn,
	            md.mm()->cm.fn);

	for (QDomElement e = doc.documentElement().firstChildElement("filter"); !e.isNull();
	     e = e.nextSiblingElement("filter")) {
		const QString name = e.attribute("name");
		const Found found = findFilter(pm, name);
		if (found.plugin == nullptr) {
			std::printf("Problem with filter: %s\nno such filter\n", qUtf8Printable(name));
			printLog(md.Log);
			return 255;
		}
		std::printf("Starting filter: %s\n", qUtf8Printable(name));
		std::fflush(stdout);
		try {
			RichParameterList params = found.plugin->initParameterList(found.action, md);
			for (QDomElement p = e.firstChildElement("Param"); !p.isNull();
			     p = p.nextSiblingElement("Param"))
				setParameter(params, p, name);
			md.mm()->updateDataMask(found.plugin->getRequirements(found.action));
			unsigned int postCondition = found.plugin->postCondition(found.action);
			found.plugin->applyFilter(found.action, params, md, postCondition, &progress);
		} catch (const std::exception &ex) {
			printLog(md.Log);
			std::printf("Problem with filter: %s\n%s\n", qUtf8Printable(name), ex.what());
			return 255;
		}
	}
	printLog(md.Log);

	for (const Output &o : a.outputs) {
		MeshModel *m = md.mm();
		if (o.layer >= 0) {
			m = md.nextMesh();
			for (int k = 0; k < o.layer && m != nullptr; ++k)
				m = md.nextMesh(m);
		}
		if (m == nullptr) {
			std::printf("No layer %d to save into %s\n", o.layer, qUtf8Printable(o.path));
			continue; // as meshlabserver: the other outputs are still saved
		}
		const int rc = vcg::tri::io::ExporterPLY<CMeshO>::Save(
			m->cm, qUtf8Printable(o.path), o.mask | vcg::tri::io::Mask::IOM_VERTCOORD, true);
		if (rc != 0) {
			std::printf("Failed saving %s: %s\n", qUtf8Printable(o.path),
			            vcg::tri::io::ExporterPLY<CMeshO>::ErrorMsg(rc));
			return 255;
		}
		std::printf("Saved layer %s into %s\n", qUtf8Printable(m->label()), qUtf8Printable(o.path));
	}
	return 0;
}

int dump(PluginManager &pm, const Args &a)
{
	// A document with one triangle, for the filters whose defaults depend on
	// the mesh.
	MeshDocument md;
	MeshModel *m = md.addNewMesh("", "triangle");
	vcg::tri::Allocator<CMeshO>::AddVertices(m->cm, 3);
	m->cm.vert[1].P() = Point3m(1, 0, 0);
	m->cm.vert[2].P() = Point3m(0, 1, 0);
	vcg::tri::Allocator<CMeshO>::AddFace(m->cm, &m->cm.vert[0], &m->cm.vert[1], &m->cm.vert[2]);
	m->updateBoxAndNormals();

	QJsonArray filters;
	for (FilterPlugin *p : pm.filterPluginIterator()) {
		for (QAction *action : p->actions()) {
			QJsonObject f;
			f["name"] = p->filterName(action);
			f["plugin"] = p->pluginName();
			f["class"] = int(p->getClass(action));
			f["info"] = p->filterInfo(action);
			// What the filter declares it changes (postCondition).
			const int post = p->postCondition(action);
			QJsonArray changes;
			const std::pair<int, const char *> masks[] = {
				{MeshModel::MM_VERTCOLOR, "vertex colour"},
				{MeshModel::MM_VERTQUALITY, "vertex quality"},
				{MeshModel::MM_FACECOLOR, "face colour"},
				{MeshModel::MM_FACEQUALITY, "face quality"},
				{MeshModel::MM_VERTNUMBER, "vertex number"},
				{MeshModel::MM_FACENUMBER, "face number"}};
			for (const auto &m : masks)
				if ((post & m.first) == m.first)
					changes.append(m.second);
			f["post_condition"] = changes;
			QJsonArray params;
			RichParameterList list;
			try {
				list = p->initParameterList(action, md);
			} catch (const std::exception &e) {
				// Some filters need more of the mesh than a triangle
				// (vcg::MissingComponentException).
				f["parameters_error"] = QString::fromUtf8(e.what());
			}
			for (const RichParameter &rp : list) {
				QJsonObject o;
				o["name"] = rp.name();
				o["type"] = rp.stringType();
				o["description"] = rp.fieldDescription();
				const Value &v = rp.value();
				if (v.isBool())
					o["default"] = v.getBool();
				else if (v.isInt())
					o["default"] = v.getInt();
				else if (v.isFloat())
					o["default"] = double(v.getFloat());
				params.append(o);
			}
			f["parameters"] = params;
			filters.append(f);
		}
	}
	QJsonObject root;
	root["meshlab"] = QString::fromStdString(meshlab::meshlabVersion());
	root["filters"] = filters;
	QFile out(a.dump);
	if (!out.open(QIODevice::WriteOnly)) {
		std::fprintf(stderr, "meshlab_runner: cannot write %s\n", qUtf8Printable(a.dump));
		return 2;
	}
	out.write(QJsonDocument(root).toJson());
	std::printf("%d filters written into %s\n", int(filters.size()), qUtf8Printable(a.dump));
	return 0;
}

} // namespace

int main(int argc, char **argv)
{
	// No X server needed: the filters run without OpenGL.
	if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM"))
		qputenv("QT_QPA_PLATFORM", "offscreen");
	QApplication app(argc, argv);
	const Args a = parse(argc, argv);

	PluginManager &pm = meshlab::pluginManagerInstance();
	try {
		pm.loadPlugins(QDir(a.plugins));
	} catch (const std::exception &e) {
		// Some system plugins may fail; the test checks that ours loaded.
		std::printf("Warning: %s\n", e.what());
	}
	std::printf("%u plugins loaded from %s (MeshLab %s)\n", pm.size(), qUtf8Printable(a.plugins),
	            meshlab::meshlabVersion().c_str());
	std::fflush(stdout);
	return a.dump.isEmpty() ? runScript(pm, a) : dump(pm, a);
}
